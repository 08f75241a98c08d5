// SPDX-License-Identifier: MIT
// estimator: the paper's 30-sample moving average against the edge-timing Kalman filter, with the
// UR5 still, on the 2 Hz sine and on the replayed head trajectory: the estimated helmet pose and
// velocity (e_x, e_x_dot) against the plant's exact relative motion.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis.hpp"
#include "lab_run.hpp"

namespace petmoco::experiment {
namespace {

constexpr double kSkipS = 1.0;  // left out of the statistics (start from rest, filter fill)

struct EstimatorResult {
  double pose_latency_s = NAN, velocity_latency_s = NAN;
  MeanSd pose_error;              ///< |e_x - truth| on the moving axis, no shift (mm)
  MeanSd pose_error_xyz;          ///< |e_x - truth| translation norm, no shift (mm)
  MeanSd velocity_error;          ///< |e_x_dot - truth| on the moving axis, no shift (mm/s)
  MeanSd velocity_error_shifted;  ///< the same after the estimator's own velocity latency
  int axis = 0;
};

/// e_x and e_x_dot of the run against the plant's truth on the translation axis that moves most.
EstimatorResult analyse(const LabSeries& s) {
  EstimatorResult r;
  double best = -1.0;
  for (int ax = 0; ax < 3; ++ax) {
    std::vector<double> x;
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (s.t[i] >= kSkipS) x.push_back(s.truth[i].translation_mm[ax]);
    }
    const double sd = meanSd(x).sd;
    if (sd > best) {
      best = sd;
      r.axis = ax;
    }
  }
  const int ax = r.axis;
  Signal truth_pos, truth_vel;
  std::vector<double> t, pos, vel, exyz;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    truth_pos.t.push_back(s.t[i]);
    truth_pos.x.push_back(s.truth[i].translation_mm[ax]);
    truth_pos.dx.push_back(s.truth_twist[i][ax]);
    truth_vel.t.push_back(s.t[i]);
    truth_vel.x.push_back(s.truth_twist[i][ax]);
    if (s.t[i] < kSkipS || !s.fk_ok[i]) continue;
    t.push_back(s.t[i]);
    pos.push_back(s.ex[i][ax]);
    vel.push_back(s.exd[i][ax]);
    exyz.push_back((s.ex[i].head<3>() - s.truth[i].translation_mm).norm());
  }
  const ShiftFit fp = fitShift(t, pos, truth_pos, -0.02, 0.08);
  const ShiftFit fv = fitShift(t, vel, truth_vel, -0.02, 0.08);
  r.pose_latency_s = fp.tau_s;
  r.velocity_latency_s = fv.tau_s;
  r.pose_error = residual(t, pos, truth_pos, 0.0);
  r.pose_error_xyz = meanSd(exyz);
  r.velocity_error = residual(t, vel, truth_vel, 0.0);
  r.velocity_error_shifted = fv.abs_error;
  return r;
}

std::string fmt(double v, int digits = 2) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
std::string fmt(const MeanSd& m) { return fmt(m.mean) + " ± " + fmt(m.sd); }
std::string ratio(double a, double b) {
  return b != 0.0 && std::isfinite(a / b) ? fmt(a / b) : "–";
}

void runEstimator(Context& ctx) {
  const Options& o = ctx.options();
  // The inputs: the sine of the sine experiment (faded in) and the head trajectory.
  const double sine_s = o.duration_s > 0 ? o.duration_s : 4.0;
  const motion::Trajectory sine = sineTrajectory(o, sine_s + 0.5);
  double head_s = o.duration_s;
  const motion::Trajectory head = headTrajectory(ctx, &head_s);

  struct Input {
    const char* name;
    const motion::Trajectory* trajectory;
    double duration_s;
  };
  const Input inputs[] = {{"sine", &sine, sine_s}, {"head", &head, head_s}};
  const app::Estimator estimators[] = {app::Estimator::kMovingAverage,
                                       app::Estimator::kEdgeTimingKalman};
  Report& r = ctx.report();
  Table table;
  table.title =
      "Estimated helmet pose and velocity against the plant's truth, UR5 still, t >= 1 s "
      "(MA = the paper's 30-sample moving average, KF = the edge-timing Kalman filter; "
      "ratio = MA / KF)";
  table.header = {"input", "quantity", "unit", "MA (paper)", "KF (ours)", "ratio MA / KF"};
  for (const Input& in : inputs) {
    EstimatorResult res[2];
    for (int k = 0; k < 2; ++k) {
      Options ok = o;
      ok.encoder.estimator = estimators[k];
      const std::string dir = ctx.path(std::string(in.name) + "_" + app::toString(estimators[k]));
      std::filesystem::create_directories(dir);
      Context sub(ok, dir, r);
      sub.progress(std::string("estimator: ") + in.name + ", " + app::toString(estimators[k]));
      cosim::LabConfig cfg = labConfig(ok, *in.trajectory);
      cfg.compensate = false;
      res[k] = analyse(runLab(sub, cfg, in.duration_s));
    }
    const char axis = static_cast<char>('x' + res[0].axis);
    auto add = [&](const std::string& q, const char* unit, double ma, double kf, int digits,
                   const std::string& ma_s, const std::string& kf_s) {
      table.rows.push_back({in.name, q + " (" + axis + ")", unit,
                            ma_s.empty() ? fmt(ma, digits) : ma_s,
                            kf_s.empty() ? fmt(kf, digits) : kf_s, ratio(ma, kf)});
      r.metric({std::string(in.name) + ": " + q + " (MA)", unit, ma, NAN, NAN, NAN, "the paper's"});
      r.metric({std::string(in.name) + ": " + q + " (KF)", unit, kf, NAN, NAN, NAN, "ours"});
    };
    add("pose latency", "ms", 1e3 * res[0].pose_latency_s, 1e3 * res[1].pose_latency_s, 2, "", "");
    add("velocity latency", "ms", 1e3 * res[0].velocity_latency_s, 1e3 * res[1].velocity_latency_s,
        2, "", "");
    add("velocity error, |e| mean ± SD", "mm/s", res[0].velocity_error.mean,
        res[1].velocity_error.mean, 2, fmt(res[0].velocity_error), fmt(res[1].velocity_error));
    add("velocity noise after own latency, |e| mean ± SD", "mm/s",
        res[0].velocity_error_shifted.mean, res[1].velocity_error_shifted.mean, 3,
        fmt(res[0].velocity_error_shifted), fmt(res[1].velocity_error_shifted));
    add("pose error, |e| mean ± SD", "mm", res[0].pose_error.mean, res[1].pose_error.mean, 3,
        fmt(res[0].pose_error), fmt(res[1].pose_error));
    table.rows.push_back({in.name, "pose error, xyz norm, mean ± SD", "mm",
                          fmt(res[0].pose_error_xyz), fmt(res[1].pose_error_xyz),
                          ratio(res[0].pose_error_xyz.mean, res[1].pose_error_xyz.mean)});
    char buf[300];
    std::snprintf(
        buf, sizeof buf,
        "%s: goal latency <= 5 ms at equal or lower velocity noise: KF velocity latency "
        "%.2f ms (%s), noise SD %.3f against the MA's %.3f mm/s (%s).",
        in.name, 1e3 * res[1].velocity_latency_s,
        1e3 * res[1].velocity_latency_s <= 5.0 ? "met" : "NOT met",
        res[1].velocity_error_shifted.sd, res[0].velocity_error_shifted.sd,
        res[1].velocity_error_shifted.sd <= res[0].velocity_error_shifted.sd ? "met" : "NOT met");
    ctx.note(buf);
  }
  r.table(table);
  ctx.note(
      "Latency: the least-squares time shift (equivalently the cross-correlation peak) of "
      "the estimate onto the plant's exact relative motion, searched in -20..80 ms on a 0.1 ms "
      "grid, on the translation axis that moves most; errors without a shift are what the "
      "controller sees.");
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(estimator,
                   "The paper's moving average against the edge-timing Kalman filter, UR5 still: "
                   "latency, velocity error, pose error (sine and head motion)",
                   0.0, &petmoco::experiment::runEstimator)
