#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Figures of petmoco-experiment (like the paper's), from the figure CSVs an experiment writes.

Usage: plot_experiment.py KIND DIR OUT.png
  (KIND: sine, ramp, replay, coarse, clearance, fine, fine_budget, calibration, pet)
Needs Debian's python3-numpy and python3-matplotlib (/usr/bin/python3).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def sine(d, out):
    x = load(d + "/sine_figure.csv")
    t = x["t_s"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    ax[0, 0].plot(t, x["ur3_mm"], label="UR3")
    ax[0, 0].plot(t, x["strings_mm"], "--", label="strings")
    ax[0, 0].set_ylabel("displacement (mm)")
    ax[0, 0].legend(loc="upper right")
    ax[0, 0].set_title("(a) displacement")
    ax[0, 1].plot(t, x["error_mm"], lw=0.6)
    ax[0, 1].set_ylabel("difference (mm)")
    ax[0, 1].set_title("(d) after latency correction")
    ax[1, 0].plot(t, x["ur3_mm_s"], label="UR3")
    ax[1, 0].plot(t, x["strings_mm_s"], lw=0.6, label="strings")
    ax[1, 0].set_ylabel("velocity (mm/s)")
    ax[1, 0].legend(loc="upper right")
    ax[1, 0].set_title("(b) velocity")
    ax[1, 1].plot(t, x["error_mm_s"], lw=0.6)
    ax[1, 1].set_ylabel("difference (mm/s)")
    ax[1, 1].set_title("(e)")
    ax[2, 0].plot(t, x["ur3_mm_s"], label="UR3")
    ax[2, 0].plot(t, x["filtered_mm_s"], label="strings, filtered")
    ax[2, 0].set_ylabel("velocity (mm/s)")
    ax[2, 0].legend(loc="upper right")
    ax[2, 0].set_title("(c) filtered velocity")
    ax[2, 1].plot(t, x["filtered_error_mm_s"], lw=0.6)
    ax[2, 1].set_ylabel("difference (mm/s)")
    ax[2, 1].set_title("(f) after measurement and filter latency")
    for a in ax[2]:
        a.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def ramp(d, out):
    x = load(d + "/ramp_figure.csv")
    lag = load(d + "/ramp_lag.csv")
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(x["t_s"], x["commanded_mm"], label="commanded")
    ax[0].plot(x["t_s"], x["ur3_mm"], "--", label="UR3 reported")
    ax[0].set_ylabel("displacement (mm)")
    ax[0].legend()
    ax[1].plot(lag["t_s"], lag["lag_ms"])
    ax[1].set_ylabel("lag (ms)")
    ax[1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def replay(d, out):
    x = load(d + "/replay_figure.csv")
    t = x["t_s"]
    axes = [("x", "mm"), ("y", "mm"), ("z", "mm"), ("roll", "deg"), ("pitch", "deg"),
            ("yaw", "deg")]
    fig, ax = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for k, (name, unit) in enumerate(axes):
        a = ax[k % 3, k // 3]
        a.plot(t, x["d_%s_%s" % (name, unit)], label="desired (D)")
        a.plot(t, x["m_%s_%s" % (name, unit)], "--", label="UR3 (M)")
        a.set_ylabel("%s (%s)" % (name, unit))
    ax[0, 0].legend()
    for a in ax[2]:
        a.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def coarse(d, out):
    x = load(d + "/coarse_figure.csv")
    t = x["t_s"]
    axes = [("x", "mm"), ("y", "mm"), ("z", "mm"), ("rx", "deg"), ("ry", "deg"), ("rz", "deg")]
    fig, ax = plt.subplots(6, 2, figsize=(11, 13), sharex=True)
    for k, (name, unit) in enumerate(axes):
        h = x["head_%s_%s" % (name, unit)]
        r = x["ring_%s_%s" % (name, unit)]
        ax[k, 0].plot(t, h, label="UR3 (head)")
        ax[k, 0].plot(t, r, "--", label="UR5 (ring)")
        ax[k, 0].set_ylabel("%s (%s)" % (name, unit))
        ax[k, 1].plot(t, h - r, lw=0.8)
        ax[k, 1].set_ylabel("difference (%s)" % unit)
    ax[0, 0].legend()
    for a in ax[5]:
        a.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=100)


def clearance(d, out):
    x = load(d + "/coarse_clearance.csv")
    fig, ax = plt.subplots(1, 1, figsize=(8, 3.5))
    ax.plot(x["t_s"], x["clearance_mm"])
    ax.set_ylabel("clearance (mm)")
    ax.set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def fine(d, out):
    x = load(d + "/fine_residual.csv")
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    ax[0].plot(x["t_s"], x["trail_end_ring_then_correct_mm"], lw=0.8,
               label="paper's pipeline (trail end, ring then correct)")
    ax[0].plot(x["t_s"], x["trail_fit_per_dot_mm"], lw=0.8, label="ours (trail fit, per dot)")
    ax[0].axhline(0.51, color="gray", ls="--", lw=0.8, label="paper: mean 0.51 mm")
    ax[0].set_ylabel("residual norm (mm)")
    ax[0].set_title("Norm of uncorrected distance after fine motion correction")
    ax[0].legend(loc="upper right", fontsize=8)
    ax[1].plot(x["t_s"], x["motion_mm"], lw=0.8, color="tab:gray")
    ax[1].set_ylabel("source motion in ring frame (mm)")
    ax[1].set_xlabel("time (s)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def fine_budget(d, out):
    fig, ax = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for a, (stem, title) in zip(ax, (("fine_budget_paper", "paper's pipeline"),
                                     ("fine_budget_ours", "ours"))):
        b = np.genfromtxt(d + "/" + stem + ".csv", delimiter=",", names=True, dtype=None,
                          encoding="utf-8")
        names = [str(n) for n in b["term"]]
        a.bar(range(len(names)), b["rms_mm"], color="tab:blue")
        a.set_xticks(range(len(names)))
        a.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
        a.set_title(title)
    ax[0].set_ylabel("residual RMS with that source alone (mm)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def calibration(d, out):
    fig, ax = plt.subplots(1, 1, figsize=(9, 4))
    for name, style in (("nominal", "-"), ("calibrated", "--")):
        try:
            x = load(d + "/calibration_fine_%s.csv" % name)
        except OSError:
            continue
        ax.plot(x["t_s"], x["trail_fit_per_dot_mm"], style, lw=0.8, label="ours, %s geometry" % name)
        ax.plot(x["t_s"], x["trail_end_ring_then_correct_mm"], style, lw=0.6, alpha=0.6,
                label="paper's pipeline, %s geometry" % name)
    ax.axhline(0.2, color="gray", ls=":", lw=0.8, label="goal 0.2 mm")
    ax.set_ylabel("fine residual (mm)")
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def pet(d, out):
    g = np.genfromtxt(d + "/pet_grid.csv", delimiter=",", names=True)
    v, x0, y0, z0 = float(g["voxel_mm"]), float(g["x0_mm"]), float(g["y0_mm"]), float(g["z0_mm"])
    nx, ny, nz = int(g["nx"]), int(g["ny"]), int(g["nz"])
    fig, ax = plt.subplots(2, 3, figsize=(12, 7))
    for c, name in enumerate(("static", "uncorrected", "corrected")):
        for r, (plane, ext) in enumerate((("xy", (x0, x0 + nx * v, y0, y0 + ny * v)),
                                          ("xz", (x0, x0 + nx * v, z0, z0 + nz * v)))):
            img = np.genfromtxt(d + "/pet_%s_%s.csv" % (name, plane), delimiter=",", skip_header=1)
            ax[r, c].imshow(img, origin="lower", extent=ext, cmap="gray_r", aspect="equal")
            ax[r, c].set_title("%s, %s slice" % (name, plane))
            ax[r, c].set_xlabel("x (mm)")
            ax[r, c].set_ylabel("%s (mm)" % plane[1])
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv):
    kinds = ("sine", "ramp", "replay", "coarse", "clearance", "fine", "fine_budget", "calibration",
             "pet")
    if len(argv) != 4 or argv[1] not in kinds:
        sys.stderr.write(__doc__)
        return 2
    globals()[argv[1]](argv[2], argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
