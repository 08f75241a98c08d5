// SPDX-License-Identifier: MIT
// ramp: the UR3 replays an 80 mm/s ramp up to 200 mm; its lag behind the command (the paper's
// section "Accuracy of Reproducing Human Head Motion": a mean latency of about 16 ms).
#include <cmath>
#include <filesystem>

#include "analysis.hpp"
#include "lab_run.hpp"
#include "petmoco/app/run_log.hpp"
#include "plot.hpp"
#include "poses.hpp"

namespace petmoco::experiment {
namespace {

constexpr double kStartS = 0.5;  // the ramp starts here

void runRamp(Context& ctx) {
  const Options& o = ctx.options();
  const int ax = o.ramp_axis == 'x' ? 0 : o.ramp_axis == 'y' ? 1 : 2;
  const double v = o.ramp_speed_mm_s, d = o.ramp_distance_mm;
  const double t_ramp = d / v;
  const double duration = o.duration_s > 0 ? o.duration_s : kStartS + t_ramp + 1.0;
  const motion::Trajectory head =
      synthetic(o.replay_rate_hz, duration + 0.5, [&](double t, double* p, double* vel, double*) {
        const double u = std::clamp(t - kStartS, 0.0, t_ramp);
        p[ax] = v * u;
        vel[ax] = t >= kStartS && t < kStartS + t_ramp ? v : 0.0;  // the sample at the corner moves
      });
  // The robot's open-loop response (the paper: the UR3 controller "serves as a representation of
  // the open-loop response"): velocity feed-forward alone, K_p = 0. The position feedback of the
  // replay controller would pull the lag towards zero on a long ramp (measured as well below).
  cosim::LabConfig cfg = labConfig(o, head);
  cfg.compensate = false;  // the UR3 alone
  cfg.replay.kp_translation_per_s = cfg.replay.kp_rotation_per_s = 0.0;
  const LabSeries s = runLab(ctx, cfg, duration);
  std::filesystem::create_directories(ctx.path("closed-loop"));
  Context closed_ctx(o, ctx.path("closed-loop"), ctx.report());
  cosim::LabConfig closed_cfg = labConfig(o, head);
  closed_cfg.compensate = false;
  const LabSeries closed = runLab(closed_ctx, closed_cfg, duration);

  // Commanded (the replay's x_d at each step) and reported (the UR3's 125 Hz stream), both in the
  // helmet's start frame.
  const PoseSample& d0 = s.desired.front();
  Signal cmd;
  for (const PoseSample& x : s.desired) {
    cmd.t.push_back(x.t);
    cmd.x.push_back(displacementMm(x, d0)[ax]);
    cmd.dx.push_back(velocityMm(x, d0)[ax]);
  }
  const PoseSample& u0 = s.helmet_ur3.front();
  std::vector<double> t, x, inst;
  for (const PoseSample& u : s.helmet_ur3) {
    if (u.t < kStartS || u.t > kStartS + t_ramp + 0.3) continue;  // the ramp and its end
    t.push_back(u.t);
    x.push_back(displacementMm(u, u0)[ax]);
  }
  const ShiftFit fit = fitShift(t, x, cmd, -0.02, 0.1);
  std::vector<double> tc, xc;
  const PoseSample& c0 = closed.helmet_ur3.front();
  for (const PoseSample& u : closed.helmet_ur3) {
    if (u.t < kStartS || u.t > kStartS + t_ramp + 0.3) continue;
    tc.push_back(u.t);
    xc.push_back(displacementMm(u, c0)[ax]);
  }
  const ShiftFit fit_closed = fitShift(tc, xc, cmd, -0.02, 0.1);
  // The instantaneous lag on the constant-speed part: (commanded - reported) / speed.
  std::vector<double> inst_t;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < kStartS + 0.1 || t[i] > kStartS + t_ramp - 0.05) continue;
    inst.push_back(1e3 * (cmd.at(t[i]) - x[i]) / v);
    inst_t.push_back(t[i]);
  }
  const MeanSd lag = meanSd(inst);
  {
    app::CsvFile f(ctx.path("ramp_figure.csv"), "t_s,commanded_mm,ur3_mm");
    for (const PoseSample& u : s.helmet_ur3) {
      f.row("%.6f,%.4f,%.4f", u.t, cmd.at(u.t), displacementMm(u, u0)[ax]);
    }
    f.close();
    app::CsvFile g(ctx.path("ramp_lag.csv"), "t_s,lag_ms");
    for (std::size_t i = 0; i < inst.size(); ++i) g.row("%.6f,%.3f", inst_t[i], inst[i]);
    g.close();
  }
  Report& r = ctx.report();
  r.metric({"UR3 lag, 80 mm/s ramp (least-squares shift)", "ms", 1e3 * fit.tau_s, NAN, 16.0, NAN,
            "time shift that best aligns the UR3's reported position with the commanded ramp, "
            "from the ramp's start to 0.3 s after its end"});
  r.metric({"UR3 lag on the constant-speed part", "ms", lag.mean, lag.sd, 16.0, NAN,
            "(commanded - reported) / speed, mean ± SD"});
  r.metric({"UR3 lag with the replay's position feedback (K_p as configured)", "ms",
            1e3 * fit_closed.tau_s, NAN, NAN, NAN,
            "the same fit, the paper's UR3 controller with K_p; logs in closed-loop/"});
  r.figure(
      {"No figure in the paper: the text reports a mean latency of about 16 ms for a ramp of "
       "80 mm/s up to 200 mm",
       plot(ctx, "ramp", "ramp.png"),
       "This run: commanded ramp and the UR3's reported position; the lag over time"});
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "Ramp: %.0f mm/s for %.0f mm along the helmet's %c axis through the paper's UR3 "
                "controller, feed-forward only (K_p 0; the closed-loop run uses K_p %.1f/s), "
                "speedl a = %.1f m/s^2 every replay step.",
                v, d, o.ramp_axis, o.replay.kp_translation_per_s,
                o.replay_loop.speedl_acceleration_m_s2);
  ctx.note(buf);
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(ramp, "UR3 80 mm/s ramp to 200 mm: the robot's lag (about 16 ms)", 0.0,
                   &petmoco::experiment::runRamp)
