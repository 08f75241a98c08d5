// SPDX-License-Identifier: MIT
// replay: the UR3 reproduces a recorded head trajectory; the statistics of the desired (D) and
// measured (M) motion (the paper's Table 1 and Fig. 6).
#include <cmath>
#include <cstdio>

#include "analysis.hpp"
#include "lab_run.hpp"
#include "paper_table1.hpp"
#include "petmoco/app/run_log.hpp"
#include "plot.hpp"
#include "poses.hpp"

namespace petmoco::experiment {
namespace {

constexpr double kSkipS = 1.0;  // the paper's table leaves out the first second

std::string num(double v) {
  char buf[32];
  const double a = std::fabs(v);
  std::snprintf(buf, sizeof buf, a >= 100 ? "%.0f" : a >= 10 ? "%.1f" : "%.2f", v);
  return buf;
}

void runReplay(Context& ctx) {
  double duration = ctx.options().duration_s;
  const motion::Trajectory head = headTrajectory(ctx, &duration);
  cosim::LabConfig cfg = labConfig(ctx.options(), head);
  cfg.compensate = false;  // the UR3's reproduction does not depend on the UR5
  const LabSeries s = runLab(ctx, cfg, duration);

  // D: the trajectory's own pose, velocity and acceleration (mm, deg; t >= 1 s).
  std::array<std::vector<double>, 6> dp, dv, da, mp, mv, ma;
  for (const auto& x : head.samples) {
    if (x.t < kSkipS || x.t > duration) continue;
    for (std::size_t k = 0; k < 6; ++k) {
      dp[k].push_back(x.pose[k]);
      dv[k].push_back(x.velocity[k]);
      da[k].push_back(x.acceleration[k]);
    }
  }
  // M: x_m and x_dot_m recorded from the robot at the replay steps, in the helmet's start frame
  // (rotations as Euler ZYX, their rates from the angular velocity); the acceleration by a
  // first-order Savitzky-Golay differentiation of x_dot_m (the paper's method; frame 17, order 4).
  const PoseSample& m0 = s.measured.front();
  std::array<std::vector<double>, 6> vel_all;
  std::vector<double> t_all;
  for (const PoseSample& m : s.measured) {
    const Eigen::Vector3d p = displacementMm(m, m0), a = anglesDeg(m, m0);
    const Eigen::Vector3d v = velocityMm(m, m0), w = angleRatesDeg(m, m0);
    t_all.push_back(m.t);
    for (int k = 0; k < 3; ++k) {
      vel_all[static_cast<std::size_t>(k)].push_back(v[k]);
      vel_all[static_cast<std::size_t>(k + 3)].push_back(w[k]);
    }
    if (m.t - m0.t < kSkipS) continue;
    for (int k = 0; k < 3; ++k) {
      mp[static_cast<std::size_t>(k)].push_back(p[k]);
      mp[static_cast<std::size_t>(k + 3)].push_back(a[k]);
      mv[static_cast<std::size_t>(k)].push_back(v[k]);
      mv[static_cast<std::size_t>(k + 3)].push_back(w[k]);
    }
  }
  const bool long_enough = t_all.size() >= 17;  // the Savitzky-Golay frame
  if (!long_enough) ctx.note("The run is shorter than one Savitzky-Golay frame: no accelerations.");
  for (std::size_t k = 0; k < 6 && long_enough; ++k) {
    const std::vector<double> acc = savgolDerivative(vel_all[k], ctx.options().replay_rate_hz);
    for (std::size_t i = 0; i < acc.size(); ++i) {
      if (t_all[i] - m0.t >= kSkipS) ma[k].push_back(acc[i]);
    }
  }
  Table table;
  table.title =
      "Table 1: mean and SD of position, velocity and acceleration, desired (D) and measured (M); "
      "mm, mm/s, mm/s^2 (deg for the rotations); the paper's values, then this run's";
  table.header = {"axis", "paper displ. mean", "SD", "vel. mean", "SD", "acc. mean",
                  "SD",   "run displ. mean",   "SD", "vel. mean", "SD", "acc. mean",
                  "SD"};
  double vel_sd_ratio[6] = {};
  for (std::size_t k = 0; k < 6; ++k) {
    const MeanSd d[3] = {meanSd(dp[k]), meanSd(dv[k]), meanSd(da[k])};
    const MeanSd m[3] = {meanSd(mp[k]), meanSd(mv[k]), meanSd(ma[k])};
    std::vector<std::string> rd = {std::string(kTable1[k].axis) + ", D"};
    std::vector<std::string> rm = {std::string(kTable1[k].axis) + ", M"};
    for (int c = 0; c < 6; ++c) rd.push_back(num(kTable1[k].d[c]));
    for (int c = 0; c < 6; ++c) rm.push_back(num(kTable1[k].m[c]));
    for (int c = 0; c < 3; ++c) {
      rd.push_back(num(d[c].mean));
      rd.push_back(num(d[c].sd));
      rm.push_back(num(m[c].mean));
      rm.push_back(num(m[c].sd));
    }
    table.rows.push_back(rd);
    table.rows.push_back(rm);
    vel_sd_ratio[k] = d[1].sd / kTable1[k].d[3];
    // The fidelity of the reproduction: M against D of this run (the paper's M against its D).
    ctx.report().metric({std::string(kTable1[k].axis) + " velocity SD, M/D", "", m[1].sd / d[1].sd,
                         NAN, kTable1[k].m[3] / kTable1[k].d[3], NAN,
                         "ratio of the measured to the desired velocity SD"});
  }
  ctx.report().table(table);
  char buf[400];
  std::snprintf(
      buf, sizeof buf,
      "This run's input against the paper's: the desired velocity SD is %.1f / %.1f / %.1f "
      "times the paper's in x / y / z and %.1f / %.1f / %.1f in roll / pitch / yaw (Table 1, "
      "D rows; coarse compares the tracking errors per unit of input speed).",
      vel_sd_ratio[0], vel_sd_ratio[1], vel_sd_ratio[2], vel_sd_ratio[3], vel_sd_ratio[4],
      vel_sd_ratio[5]);
  ctx.note(buf);
  {
    app::CsvFile f(ctx.path("replay_figure.csv"),
                   "t_s,d_x_mm,m_x_mm,d_y_mm,m_y_mm,d_z_mm,m_z_mm,d_roll_deg,m_roll_deg,"
                   "d_pitch_deg,m_pitch_deg,d_yaw_deg,m_yaw_deg");
    const PoseSample& d0 = s.desired.front();
    for (std::size_t i = 0; i < s.desired.size() && i < s.measured.size(); ++i) {
      const kin::Vector6 d = sixAxes(s.desired[i], d0), m = sixAxes(s.measured[i], m0);
      f.row("%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", s.desired[i].t,
            d[0], m[0], d[1], m[1], d[2], m[2], d[3], m[3], d[4], m[4], d[5], m[5]);
    }
    f.close();
  }
  ctx.report().figure(
      {"Fig. 6: response of the UR3 reproducing human head motion in all three axes: after a "
       "slight lag at the beginning the UR3 executes the commanded motion with high accuracy",
       plot(ctx, "replay", "replay.png"),
       "This run: desired (D) and measured (M) helmet motion, x, y, z and roll, pitch, yaw"});
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(replay, "UR3 reproducing the head trajectory: Table 1 and Fig. 6", 0.0,
                   &petmoco::experiment::runReplay)
