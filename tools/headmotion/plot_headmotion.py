#!/usr/bin/python3
# SPDX-License-Identifier: MIT
# Plots a petmoco head trajectory CSV (six axes: pose, velocity, acceleration) to a PNG.
# Usage: /usr/bin/python3 plot_headmotion.py TRAJECTORY.csv OUT.png
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(argv):
    if len(argv) != 3:
        sys.stderr.write("usage: plot_headmotion.py TRAJECTORY.csv OUT.png\n")
        return 2
    with open(argv[1]) as f:
        lines = [line for line in f if line.strip() and not line.startswith("#")]
    names = lines[0].strip().split(",")
    values = np.loadtxt(lines[1:], delimiter=",", ndmin=2)
    data = {name: values[:, k] for k, name in enumerate(names)}
    t = data["t"]
    axes = [("x", "mm"), ("y", "mm"), ("z", "mm"), ("roll", "deg"), ("pitch", "deg"), ("yaw", "deg")]
    fig, grid = plt.subplots(6, 3, figsize=(13, 13), sharex=True)
    for row, (name, unit) in enumerate(axes):
        for col, (prefix, suffix, title) in enumerate(
                [("", "", "pose"), ("v", "/s", "velocity"), ("a", "/s²", "acceleration")]):
            ax = grid[row][col]
            ax.plot(t, data[prefix + name], lw=0.8)
            ax.set_ylabel("%s%s (%s%s)" % (prefix, name, unit, suffix))
            ax.grid(True, lw=0.3)
            if row == 0:
                ax.set_title(title)
    for ax in grid[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle(argv[1])
    fig.tight_layout()
    fig.savefig(argv[2], dpi=80)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
