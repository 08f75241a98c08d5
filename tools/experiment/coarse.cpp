// SPDX-License-Identifier: MIT
// coarse: the UR5 compensates while the UR3 replays the head trajectory (the paper's section
// "Coarse Motion Correction" and Fig. 8): tracking error, lag, clearance.
#include "coarse.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "../common/data_paths.hpp"
#include "analysis.hpp"
#include "paper_table1.hpp"
#include "petmoco/app/run_log.hpp"
#include "plot.hpp"
#include "poses.hpp"

namespace petmoco::experiment {
namespace {

constexpr double kSkipS = kCoarseSkipS;  // left out of the error statistics (start from rest)

/// The ring pose (UR5 base frame) at time t from the UR5's 125 Hz stream: position by cubic
/// Hermite with the reported speed, rotation by slerp.
PoseSample ringAt(const std::vector<PoseSample>& ring, double t, std::size_t& hint) {
  while (hint + 2 < ring.size() && ring[hint + 1].t <= t) ++hint;
  const PoseSample& a = ring[hint];
  const PoseSample& b = ring[std::min(hint + 1, ring.size() - 1)];
  PoseSample out = a;
  out.t = t;
  const double h = b.t - a.t;
  if (!(h > 0.0) || t <= a.t) return out;
  if (t >= b.t) return b;
  const double u = (t - a.t) / h, u2 = u * u, u3 = u2 * u;
  out.p = (2 * u3 - 3 * u2 + 1) * a.p + (u3 - 2 * u2 + u) * h * a.v + (-2 * u3 + 3 * u2) * b.p +
          (u3 - u2) * h * b.v;
  out.R = kin::expSo3(u * kin::logSo3(b.R * a.R.transpose())) * a.R;
  out.v = a.v + u * (b.v - a.v);
  out.w = a.w + u * (b.w - a.w);
  return out;
}

/// Fills res.budget from the series (see CoarseResult::LagBudget).
void lagBudget(const LabSeries& s, CoarseResult& res) {
  const double end = res.end_s;
  // The mean over the translation axes of fitShift(follower, leader) in [lo, hi].
  const auto shift = [](const std::vector<double>& t, const std::array<std::vector<double>, 3>& f,
                        const std::array<Signal, 3>& leader, double lo, double hi) {
    double sum = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const ShiftFit fit = fitShift(t, f[k], leader[k], lo, hi);
      if (fit.n > 0 && std::isfinite(fit.tau_s)) {
        sum += fit.tau_s;
        ++n;
      }
    }
    return n > 0 ? sum / n : NAN;
  };
  {
    std::vector<double> t;
    std::array<std::vector<double>, 3> raw, filtered;
    std::array<Signal, 3> truth, raw_sig;
    for (std::size_t i = 0; i < s.t.size() && s.t[i] <= end; ++i) {
      if (!s.fk_ok[i] || s.t[i] < kSkipS) continue;
      t.push_back(s.t[i]);
      for (std::size_t k = 0; k < 3; ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        raw[k].push_back(s.fk[i].translation_mm[kk]);
        filtered[k].push_back(s.ex[i][kk]);
        truth[k].t.push_back(s.t[i]);
        truth[k].x.push_back(s.truth[i].translation_mm[kk]);
        raw_sig[k].t.push_back(s.t[i]);
        raw_sig[k].x.push_back(s.fk[i].translation_mm[kk]);
      }
    }
    if (t.size() > 100) {
      res.budget.measurement_s = shift(t, raw, truth, -0.01, 0.03);
      res.budget.filter_s = shift(t, filtered, raw_sig, -0.01, 0.05);
    }
  }
  {
    std::vector<double> t, age, ke;
    std::array<std::vector<double>, 3> v;
    std::array<Signal, 3> cmd;
    for (std::size_t j = 0; j < s.ring.size() && j < s.command.size(); ++j) {
      if (s.ring[j].t < kSkipS || s.ring[j].t > end) continue;
      t.push_back(s.ring[j].t);
      age.push_back(s.measurement_age_s[j]);
      ke.push_back(s.k_e_t[j]);
      for (std::size_t k = 0; k < 3; ++k) {
        const auto kk = static_cast<Eigen::Index>(k);
        v[k].push_back(s.ring[j].v[kk]);
        cmd[k].t.push_back(s.ring[j].t);
        cmd[k].x.push_back(s.command[j][kk]);
      }
    }
    if (t.size() > 20) {
      res.budget.sample_age_s = meanSd(age).mean;
      res.budget.mean_k_e_t = meanSd(ke).mean;
      res.budget.robot_s = shift(t, v, cmd, -0.01, 0.06);
    }
  }
  res.budget.rest_s = res.typical_lag_s - res.budget.measurement_s - res.budget.sample_age_s -
                      res.budget.filter_s - res.budget.robot_s;
}

/// Mean and SD of one trajectory column (0 pose, 1 velocity, 2 acceleration) of axis k over
/// kSkipS <= t <= end (Table 1's span).
MeanSd column(const motion::Trajectory& tr, int what, std::size_t k, double end) {
  std::vector<double> x;
  for (const auto& p : tr.samples) {
    if (p.t < kSkipS || p.t > end) continue;
    x.push_back(what == 0 ? p.pose[k] : what == 1 ? p.velocity[k] : p.acceleration[k]);
  }
  return meanSd(x);
}

/// RMS of the input's x-y, xyz and rotation velocity and the x-y velocity's mean |v| / RMS over
/// kSkipS <= t <= end (the trajectory's own velocity columns).
struct InputSpeed {
  double rms_xy = 0.0, rms_xyz = 0.0, rms_rot = 0.0, xy_mean_abs_over_rms = 0.0;
};
InputSpeed inputSpeed(const motion::Trajectory& tr, double end) {
  double sum_xy = 0.0, sum_xyz = 0.0, sum_rot = 0.0, sum_abs_xy = 0.0;
  std::size_t n = 0;
  for (const auto& x : tr.samples) {
    if (x.t < kSkipS || x.t > end) continue;
    const double vxy = x.velocity[0] * x.velocity[0] + x.velocity[1] * x.velocity[1];
    sum_abs_xy += std::sqrt(vxy);
    sum_xy += vxy;
    sum_xyz += vxy + x.velocity[2] * x.velocity[2];
    sum_rot += x.velocity[3] * x.velocity[3] + x.velocity[4] * x.velocity[4] +
               x.velocity[5] * x.velocity[5];
    ++n;
  }
  const double nd = static_cast<double>(std::max<std::size_t>(n, 1));
  InputSpeed v;
  v.rms_xy = std::sqrt(sum_xy / nd);
  v.rms_xyz = std::sqrt(sum_xyz / nd);
  v.rms_rot = std::sqrt(sum_rot / nd);
  v.xy_mean_abs_over_rms = sum_xy > 0.0 ? sum_abs_xy / nd / v.rms_xy : NAN;
  return v;
}

/// The input with the paper's motion statistics: per axis, the motion about its linear trend
/// (the paper removes a linear fit of the walking body from its head data) scaled so that the
/// velocity SD over the whole trajectory from kSkipS is Table 1's (D rows; the same factors for a
/// short run as for a full one); velocity and acceleration with it; then
/// faded in from rest over the first second (w = 3u^2 - 2u^3, product rule), as the virtual lab
/// does. `scale` gets the six factors.
motion::Trajectory paperStatistics(const motion::Trajectory& head, std::array<double, 6>& scale) {
  motion::Trajectory out = head;
  const double end = head.samples.empty() ? 0.0 : head.samples.back().t;
  for (std::size_t k = 0; k < 6; ++k) {
    // Least-squares line through the pose column over the whole trajectory.
    double st = 0, sx = 0, stt = 0, stx = 0;
    const auto n = static_cast<double>(head.samples.size());
    for (const auto& p : head.samples) {
      st += p.t;
      sx += p.pose[k];
      stt += p.t * p.t;
      stx += p.t * p.pose[k];
    }
    const double den = n * stt - st * st;
    const double b = den > 0.0 ? (n * stx - st * sx) / den : 0.0;
    const double c = (sx - b * st) / n;
    const double sd = column(head, 1, k, end).sd;
    scale[k] = sd > 0.0 ? kTable1[k].d[3] / sd : 1.0;
    for (auto& p : out.samples) {
      const double trend = b * p.t + c;
      p.pose[k] = trend + (p.pose[k] - trend) * scale[k];
      p.velocity[k] = b + (p.velocity[k] - b) * scale[k];
      p.acceleration[k] *= scale[k];
    }
  }
  for (auto& p : out.samples) {
    if (p.t >= 1.0) continue;
    const double u = std::max(0.0, p.t), w = 3 * u * u - 2 * u * u * u, w1 = 6 * u - 6 * u * u,
                 w2 = 6 - 12 * u;
    for (std::size_t k = 0; k < 6; ++k) {
      const double x = p.pose[k], v = p.velocity[k], a = p.acceleration[k];
      p.pose[k] = w * x;
      p.velocity[k] = w * v + w1 * x;
      p.acceleration[k] = w * a + 2 * w1 * v + w2 * x;
    }
  }
  return out;
}

}  // namespace

std::string describeControllers(const cosim::LabConfig& cfg) {
  char law[400], est[160];
  const auto& c = cfg.ur5.compensation;
  const auto& p = cfg.ur5.predictive;
  if (cfg.ur5.controller == app::Ur5Controller::kPredictive) {
    std::snprintf(law, sizeof law,
                  "the predictive compensator (docs/control.md) with K = %.1f / %.1f 1/s, robot "
                  "model period %.0f ms, latency %.1f ms, servo lag %.1f ms, horizon <= %.0f ms",
                  p.kp_translation_per_s, p.kp_rotation_per_s, 1e3 * cfg.ur5.nominal_period_s,
                  1e3 * p.robot.command_latency_s, 1e3 * p.robot.servo_time_constant_s,
                  1e3 * p.max_horizon_s);
  } else {
    std::snprintf(law, sizeof law,
                  "equation 1 with K_p = %.1f / %.1f 1/s (the paper gives no value), delta_max "
                  "%.0f mm / %.0f deg",
                  c.kp_translation_per_s, c.kp_rotation_per_s, c.delta_t_max_mm, c.delta_r_max_deg);
  }
  if (cfg.encoder.estimator == app::Estimator::kEdgeTimingKalman) {
    std::snprintf(est, sizeof est, "the edge-timing Kalman filter per string");
  } else {
    std::snprintf(est, sizeof est, "%d-sample moving average", cfg.encoder.filter_window);
  }
  char buf[700];
  std::snprintf(buf, sizeof buf,
                "Controller: %s; estimator: %s; speedl a = %.1f m/s^2, t = %.3f s.", law, est,
                cfg.ur5.speedl_acceleration_m_s2, cfg.ur5.speedl_time_s);
  return buf;
}

CoarseResult analyseCoarse(Context& ctx, const LabSeries& s) {
  CoarseResult res;
  // Tracking error over the entire travel: the helmet in the ring frame as the strings measure it
  // (the relative pose the robots' data would give, without their calibration).
  // From t = 1 s: the shipped trajectory starts in mid-stride (278 mm/s), so the first second is
  // both robots catching up from rest (the entire run is reported as well).
  std::vector<double>&exy = res.exy, &exyz = res.exyz, &erot = res.erot, &all_xy = res.all_xy;
  std::vector<double>&txy = res.txy, &txyz = res.txyz, &trot = res.trot;
  // A safety stop (the UR5 loop's latch, or either robot's protective stop) ends the
  // compensation: the UR5 stands still (or the head does) from there, so every statistic below
  // (errors, lags, the lag budget, the clearance, the input's own statistics) ends there.
  const double end = s.stop_t;
  res.end_s = std::isfinite(end) ? end : (s.t.empty() ? 0.0 : s.t.back());
  res.end_reason = std::isfinite(end) ? s.stop_reason : "the run's end";
  for (std::size_t i = 0; i < s.t.size() && s.t[i] <= end; ++i) {
    if (!s.fk_ok[i]) continue;
    const Eigen::Vector3d& p = s.fk[i].translation_mm;
    all_xy.push_back(p.head<2>().norm());
    if (s.t[i] < kSkipS) continue;
    exy.push_back(p.head<2>().norm());
    exyz.push_back(p.norm());
    erot.push_back(kRadToDeg * kin::logSo3(s.fk[i].rotation).norm());
    const Eigen::Vector3d& q = s.truth[i].translation_mm;
    txy.push_back(q.head<2>().norm());
    txyz.push_back(q.norm());
    trot.push_back(kRadToDeg * kin::logSo3(s.truth[i].rotation).norm());
  }
  // Lag: the helmet (ring pose composed with the strings' measurement) and the ring, per axis in
  // the UR5 base frame, at 1 kHz; cross-correlation over sliding 2 s windows.
  std::array<std::vector<double>, 6> helmet_ax, ring_ax;
  std::size_t hint = 0;
  PoseSample ring0, helmet0;
  bool have0 = false;
  {
    app::CsvFile f(
        ctx.path("coarse_figure.csv"),
        "t_s,head_x_mm,head_y_mm,head_z_mm,head_rx_deg,head_ry_deg,head_rz_deg,ring_x_mm,"
        "ring_y_mm,ring_z_mm,ring_rx_deg,ring_ry_deg,ring_rz_deg");
    for (std::size_t i = 0; i < s.t.size() && s.t[i] <= end; ++i) {
      if (s.t[i] < s.ring.front().t || s.t[i] > s.ring.back().t) continue;
      const PoseSample r = ringAt(s.ring, s.t[i], hint);
      PoseSample h = r;
      h.p = r.p + r.R * (1e-3 * s.fk[i].translation_mm);
      h.R = r.R * s.fk[i].rotation;
      if (!have0) {
        ring0 = r;
        helmet0 = h;
        have0 = true;
      }
      // Base-frame displacement (mm) and rotation vector relative to the start (deg).
      const Eigen::Vector3d hp = 1e3 * (h.p - helmet0.p), rp = 1e3 * (r.p - ring0.p);
      const Eigen::Vector3d hr = kRadToDeg * kin::logSo3(h.R * helmet0.R.transpose());
      const Eigen::Vector3d rr = kRadToDeg * kin::logSo3(r.R * ring0.R.transpose());
      for (int k = 0; k < 3; ++k) {
        helmet_ax[static_cast<std::size_t>(k)].push_back(hp[k]);
        ring_ax[static_cast<std::size_t>(k)].push_back(rp[k]);
        helmet_ax[static_cast<std::size_t>(k + 3)].push_back(hr[k]);
        ring_ax[static_cast<std::size_t>(k + 3)].push_back(rr[k]);
      }
      f.row("%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f", s.t[i], hp[0],
            hp[1], hp[2], hr[0], hr[1], hr[2], rp[0], rp[1], rp[2], rr[0], rr[1], rr[2]);
    }
    f.close();
  }
  std::vector<double>& lags_t = res.lags_t;
  auto& lags_all = res.lags_axis;
  for (std::size_t k = 0; k < 6; ++k) {
    lags_all[k] = slidingLags(helmet_ax[k], ring_ax[k], 1e-3, 2.0, 0.25, 0.25, k < 3 ? 2.0 : 0.5);
    if (k < 3) lags_t.insert(lags_t.end(), lags_all[k].begin(), lags_all[k].end());
  }
  {
    app::CsvFile f(ctx.path("coarse_clearance.csv"), "t_s,clearance_mm");
    for (std::size_t i = 0; i < s.ring.size(); ++i) {
      f.row("%.6f,%.3f", s.ring[i].t, s.clearance_mm[i]);
    }
    f.close();
  }
  for (std::size_t i = 0; i < s.ring.size() && s.ring[i].t <= end; ++i) {
    if (std::isfinite(s.clearance_mm[i])) res.clearance_mm.push_back(s.clearance_mm[i]);
  }

  // What a pure delay by this run's typical lag leaves on this input (the input's share of the
  // error): the head's own x-y displacement over the lag, from t = 1 s.
  const auto delayed = [&](double tau) {
    std::vector<double> out;
    if (!std::isfinite(tau) || tau < 0.0) return out;
    const auto d = static_cast<std::size_t>(std::llround(tau / 1e-3));
    for (std::size_t i = d; i < helmet_ax[0].size(); ++i) {
      if (static_cast<double>(i) * 1e-3 < kSkipS) continue;
      out.push_back(
          std::hypot(helmet_ax[0][i] - helmet_ax[0][i - d], helmet_ax[1][i] - helmet_ax[1][i - d]));
    }
    return out;
  };
  const double tau = quantile(lags_t, 0.5);
  res.typical_lag_s = tau;
  lagBudget(s, res);
  res.delay_xy = delayed(tau);
  res.paper_delay_xy = delayed(kPaperTypicalLagS);
  // The delay that leaves the paper's mean on this input: the first whole millisecond at which a
  // pure delay's mean x-y error reaches it (it grows with the delay over this range).
  res.paper_mean_delay_s = NAN;
  for (int ms = 1; ms <= 200; ++ms) {
    const std::vector<double> e = delayed(1e-3 * ms);
    if (!e.empty() && meanSd(e).mean >= kPaperMeanXyMm) {
      res.paper_mean_delay_s = 1e-3 * ms;
      break;
    }
  }
  return res;
}

namespace {

void runCoarse(Context& ctx) {
  double duration = ctx.options().duration_s;
  const motion::Trajectory head = headTrajectory(ctx, &duration);
  const cosim::LabConfig cfg = labConfig(ctx.options(), head);
  const LabSeries s = runLab(ctx, cfg, duration);
  const CoarseResult res = analyseCoarse(ctx, s);
  const auto &exy = res.exy, &exyz = res.exyz, &erot = res.erot, &all_xy = res.all_xy;
  const auto &txy = res.txy, &txyz = res.txyz, &trot = res.trot;
  const auto &lags_t = res.lags_t, &clear = res.clearance_mm, &delay_xy = res.delay_xy;
  const auto& lags_all = res.lags_axis;
  const double tau = res.typical_lag_s;
  Report& r = ctx.report();
  const std::string m_err = "|t_ring_helmet| of the strings' 1 kHz measurement, t >= 1 s";
  r.metric({"x-y tracking error, max", "mm", maxOf(exy), NAN, 14.5, NAN, m_err + " (x-y part)"});
  r.metric({"x-y tracking error, mean", "mm", meanSd(exy).mean, NAN, 5.8, NAN, m_err + " (x-y)"});
  r.metric({"xyz tracking error, max", "mm", maxOf(exyz), NAN, 15.7, NAN, m_err});
  r.metric({"xyz tracking error, mean", "mm", meanSd(exyz).mean, NAN, 6.6, NAN, m_err});
  r.metric({"x-y tracking error, max over the entire run", "mm", maxOf(all_xy), NAN, NAN, NAN,
            "including the start from rest into a trajectory that starts at 278 mm/s"});
  r.metric({"rotation tracking error, max", "deg", maxOf(erot), NAN, 3.8, NAN,
            "angle of R_ring_helmet (axis-angle)"});
  r.metric({"rotation tracking error, mean", "deg", meanSd(erot).mean, NAN, 1.1, NAN,
            "angle of R_ring_helmet (axis-angle)"});
  const std::string m_lag =
      "normalized cross-correlation of head and ring displacement per translation axis (UR5 base "
      "frame, 1 kHz), 2 s windows every 0.25 s, peak refined by a parabola";
  r.metric({"lag, typical (median)", "ms", 1e3 * quantile(lags_t, 0.5), NAN, 55.0, NAN, m_lag});
  r.metric(
      {"lag, worst (95th percentile)", "ms", 1e3 * quantile(lags_t, 0.95), NAN, 80.0, NAN, m_lag});
  r.metric({"lag, worst window", "ms", 1e3 * maxOf(lags_t), NAN, 80.0, NAN, m_lag});
  static const char* kAxes[6] = {"x", "y", "z", "rx", "ry", "rz"};
  for (std::size_t k = 0; k < 6; ++k) {
    r.metric({std::string("lag, median on ") + kAxes[k], "ms", 1e3 * quantile(lags_all[k], 0.5),
              NAN, NAN, NAN, std::to_string(lags_all[k].size()) + " windows with motion"});
  }
  r.metric({"x-y error of a pure delay by the typical lag, mean", "mm", meanSd(delay_xy).mean, NAN,
            NAN, NAN,
            "|head x-y(t) - head x-y(t - lag)|: what any follower with this lag leaves on this "
            "input"});
  r.metric({"x-y error of a pure delay by the typical lag, max", "mm", maxOf(delay_xy), NAN, NAN,
            NAN, "the same, max"});
  r.metric({"x-y error of a pure delay by the paper's 55 ms, mean", "mm",
            meanSd(res.paper_delay_xy).mean, NAN, 5.8, NAN,
            "|head x-y(t) - head x-y(t - 55 ms)| on this input, beside the paper's loop's mean"});
  r.metric({"x-y error of a pure delay by the paper's 55 ms, max", "mm", maxOf(res.paper_delay_xy),
            NAN, 14.5, NAN, "the same, max, beside the paper's loop's max"});
  r.metric({"pure delay that leaves the paper's x-y mean (5.8 mm) on this input", "ms",
            1e3 * res.paper_mean_delay_s, NAN, NAN, NAN,
            "smallest whole-ms delay whose mean x-y error reaches 5.8 mm (the paper's component "
            "latencies sum to 4 + 15 + 16 = 35 ms)"});
  r.metric({"clearance, minimum", "mm",
            clear.empty() ? NAN : *std::min_element(clear.begin(), clear.end()), NAN, NAN, NAN,
            "helmet-ring clearance of the safety monitor, every UR5 cycle up to the statistics' "
            "end"});
  r.metric({"x-y error against the plant's truth, max", "mm", maxOf(txy), NAN, NAN, NAN,
            "simulation only: the exact relative pose"});
  r.metric({"xyz error against the plant's truth, mean", "mm", meanSd(txyz).mean, NAN, NAN, NAN,
            "simulation only"});
  r.metric({"rotation error against the plant's truth, mean", "deg", meanSd(trot).mean, NAN, NAN,
            NAN, "simulation only"});
  r.figure(
      {"Fig. 8: UR5 (robot) position against UR3 (head) position for recorded head motion, "
       "the trajectories (left) and their differences (right); x-y error max 14.5 / mean "
       "5.8 mm, xyz 15.7 / 6.6 mm, rotation 3.8 / 1.1 deg, typical lag 55 ms (up to 80 ms)",
       plot(ctx, "coarse", "coarse.png"),
       "This run: head (helmet) and ring displacement per axis in the UR5 base frame, and "
       "their differences"});
  r.figure({"No figure in the paper (18 mm radial clearance between helmet and ring, sec. I)",
            plot(ctx, "clearance", "clearance.png"),
            "This run: the safety monitor's helmet-ring clearance at every UR5 cycle"});
  // The lag taken apart along the loop, each stage beside what the paper gives for it.
  const CoarseResult::LagBudget& b = res.budget;
  const std::string m_shift = "least-squares time shift, t >= 1 s, mean of the x, y, z axes";
  r.metric({"lag budget: measurement (raw string pose behind the plant's truth)", "ms",
            1e3 * b.measurement_s, NAN, 4.0, NAN,
            m_shift + "; the paper's 'about 4 ms' (sec. IV-A, strings against the UR3's stream)"});
  r.metric({"lag budget: sample age at the UR5 cycle (the 1 kHz hold)", "ms", 1e3 * b.sample_age_s,
            NAN, NAN, NAN, "mean age of the measurement each UR5 cycle used"});
  r.metric({"lag budget: the 30-sample moving average (filtered e_x behind the raw pose)", "ms",
            1e3 * b.filter_s, NAN, 15.0, NAN,
            m_shift + "; (N - 1) / 2 = 14.5 ms; the paper's 'about 15 ms' (sec. II-B)"});
  r.metric({"lag budget: the UR5 (reported TCP velocity behind the commanded twist)", "ms",
            1e3 * b.robot_s, NAN, 16.0, NAN,
            m_shift + " at the UR5's cycles: the line read at the next cycle (8 ms), the speedl "
                      "ramp, the servo lag (4 ms); the paper's 16 ms is the UR3's ramp lag, its "
                      "'robot motion latency' (sec. IV-B)"});
  r.metric({"lag budget: the rest, equation 1's closed loop (typical lag - the stages above)", "ms",
            1e3 * b.rest_s, NAN, 55.0 - 35.0, NAN,
            "K_p on e_x with only K_e^T of the feed-forward; the paper's: 55 - (4 + 15 + 16)"});
  r.metric({"mean K_e^T (share of the velocity fed forward)", "", b.mean_k_e_t, NAN, NAN, NAN,
            "equation 1's exponential gain, mean over the UR5 cycles"});
  // The input's motion statistics beside Table 1's D rows (the paper's trajectory).
  static const char* kTableAxes[6] = {"X", "Y", "Z", "roll", "pitch", "yaw"};
  for (std::size_t k = 0; k < 6; ++k) {
    const bool rot = k >= 3;
    const char* u = rot ? "deg" : "mm";
    const std::string ax = kTableAxes[k];
    r.metric({"input displacement SD, " + ax, u, column(head, 0, k, res.end_s).sd, NAN,
              kTable1[k].d[1], NAN, "the trajectory's own columns, t >= 1 s; paper: Table 1, D"});
    r.metric({"input velocity SD, " + ax, std::string(u) + "/s", column(head, 1, k, res.end_s).sd,
              NAN, kTable1[k].d[3], NAN, "the same"});
    r.metric({"input acceleration SD, " + ax, std::string(u) + "/s^2",
              column(head, 2, k, res.end_s).sd, NAN, kTable1[k].d[5], NAN, "the same"});
  }
  const std::string m_end =
      "the run's end, or the first safety stop (the UR5 loop's latch, or either robot's "
      "protective stop): every statistic of the run ends there";
  r.metric({"statistics end", "s", res.end_s, NAN, NAN, NAN, m_end});
  for (const std::string& stop : s.stops) ctx.note("Safety stop: " + stop);
  // Says when and why the statistics end (before the scaled run's notes).
  const auto noteEnd = [&ctx](const char* run, const CoarseResult& c) {
    char buf[300];
    std::snprintf(buf, sizeof buf, "The statistics%s end at t = %.3f s: %s.", run, c.end_s,
                  c.end_reason.c_str());
    ctx.note(buf);
  };
  noteEnd("", res);

  // The same controller on this input scaled to the paper's motion statistics (Table 1's
  // velocity SDs), in its own folder.
  std::array<double, 6> scale{};
  const motion::Trajectory scaled = paperStatistics(head, scale);
  CoarseResult sres;
  {
    const std::string dir = ctx.path("paper-statistics");
    std::filesystem::create_directories(dir);
    Context sub(ctx.options(), dir, r);
    sub.progress("coarse: the input scaled to the paper's motion statistics");
    cosim::LabConfig scfg = cfg;
    scfg.head = scaled;
    const LabSeries ss = runLab(sub, scfg, duration);
    sres = analyseCoarse(sub, ss);
    for (const std::string& stop : ss.stops) ctx.note("Safety stop (paper statistics): " + stop);
    noteEnd(" of the paper-statistics run", sres);
    const std::string png = plot(sub, "coarse", "coarse.png");
    r.figure({"Fig. 8 (the paper's controller on its trajectory)",
              png.empty() ? "" : "paper-statistics/" + png,
              "This run on the input scaled to the paper's statistics: head and ring per axis "
              "and their differences"});
  }
  const std::string m_scaled = "the input scaled to Table 1's velocity SDs (paper-statistics/)";
  r.metric({"paper statistics: x-y tracking error, max", "mm", maxOf(sres.exy), NAN, 14.5, NAN,
            m_scaled});
  r.metric({"paper statistics: x-y tracking error, mean", "mm", meanSd(sres.exy).mean, NAN, 5.8,
            NAN, m_scaled});
  r.metric({"paper statistics: xyz tracking error, max", "mm", maxOf(sres.exyz), NAN, 15.7, NAN,
            m_scaled});
  r.metric({"paper statistics: xyz tracking error, mean", "mm", meanSd(sres.exyz).mean, NAN, 6.6,
            NAN, m_scaled});
  r.metric({"paper statistics: rotation tracking error, max", "deg", maxOf(sres.erot), NAN, 3.8,
            NAN, m_scaled});
  r.metric({"paper statistics: rotation tracking error, mean", "deg", meanSd(sres.erot).mean, NAN,
            1.1, NAN, m_scaled});
  r.metric({"paper statistics: lag, typical (median)", "ms", 1e3 * sres.typical_lag_s, NAN, 55.0,
            NAN, m_scaled});
  r.metric({"paper statistics: x-y error of a pure delay by the paper's 55 ms, mean", "mm",
            meanSd(sres.paper_delay_xy).mean, NAN, 5.8, NAN, m_scaled});
  r.metric({"paper statistics: statistics end", "s", sres.end_s, NAN, NAN, NAN, m_end});
  // The scaled input matches Table 1's velocity SDs by construction; its displacement and
  // acceleration SDs show how far the rest of its statistics are from the paper's.
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string ax = kTableAxes[k];
    r.metric({"paper statistics: input displacement SD, " + ax, "mm",
              column(scaled, 0, k, sres.end_s).sd, NAN, kTable1[k].d[1], NAN, m_scaled});
    r.metric({"paper statistics: input acceleration SD, " + ax, "mm/s^2",
              column(scaled, 2, k, sres.end_s).sd, NAN, kTable1[k].d[5], NAN, m_scaled});
  }

  // The mean errors per unit of input speed: mean error / (typical lag x RMS desired speed),
  // the RMS from the trajectory's velocity columns (t >= 1 s) and, for the paper, from Table 1's
  // D rows (mean^2 + SD^2). A follower that is a pure delay by the lag gives mean|v| / RMS(v).
  const InputSpeed speed = inputSpeed(head, res.end_s);
  const double rms_xy = speed.rms_xy, rms_xyz = speed.rms_xyz, rms_rot = speed.rms_rot;
  const double norm_xy = meanSd(exy).mean / (tau * rms_xy);
  const double norm_xyz = meanSd(exyz).mean / (tau * rms_xyz);
  const double norm_rot = meanSd(erot).mean / (tau * rms_rot);
  const double paper_xy = 5.8 / (kPaperTypicalLagS * paperRmsVelocity(0, 1));
  const double paper_xyz = 6.6 / (kPaperTypicalLagS * paperRmsVelocity(0, 2));
  const double paper_rot = 1.1 / (kPaperTypicalLagS * paperRmsVelocity(3, 5));
  const std::string m_norm =
      "mean error / (typical lag x RMS desired speed); the paper's from its 55 ms and Table 1";
  r.metric({"x-y mean error per lag x input speed", "", norm_xy, NAN, paper_xy, NAN, m_norm});
  r.metric({"xyz mean error per lag x input speed", "", norm_xyz, NAN, paper_xyz, NAN, m_norm});
  r.metric({"rotation mean error per lag x input rate", "", norm_rot, NAN, paper_rot, NAN,
            m_norm + " (Euler-angle rates)"});
  r.metric({"pure delay by the lag: mean x-y error per lag x input speed", "",
            meanSd(delay_xy).mean / (tau * rms_xy), NAN, NAN, NAN,
            "mean|v| / RMS(v) of this input's x-y velocity, in effect"});
  const double mean_abs_over_rms = speed.xy_mean_abs_over_rms;
  // Fidelity against the paper's coarse figures (issue: within +-30 %, or the documented
  // difference that explains the gap), said part by part with this run's numbers.
  {
    struct Check {
      const char* name;
      double run, paper;
    };
    const auto verdict = [](const std::array<Check, 7>& checks) {
      std::string within, outside, unmeasured;
      for (const Check& c : checks) {
        // No value (e.g. no 2 s lag window before the statistics end at a stop).
        if (!std::isfinite(c.run)) {
          unmeasured += (unmeasured.empty() ? "" : ", ") + std::string(c.name);
          continue;
        }
        char item[80];
        std::snprintf(item, sizeof item, "%s %+.0f %%", c.name, 100.0 * (c.run / c.paper - 1.0));
        std::string& list = std::fabs(c.run / c.paper - 1.0) <= 0.30 ? within : outside;
        list += (list.empty() ? "" : ", ") + std::string(item);
      }
      return "within: " + (within.empty() ? std::string("none") : within) +
             "; outside: " + (outside.empty() ? std::string("none") : outside) +
             (unmeasured.empty() ? std::string() : "; not measured: " + unmeasured);
    };
    // The paper's seven coarse figures beside a run's.
    const auto checksOf = [](const CoarseResult& c) {
      return std::array<Check, 7>{{
          {"x-y max", maxOf(c.exy), 14.5},
          {"x-y mean", meanSd(c.exy).mean, 5.8},
          {"xyz max", maxOf(c.exyz), 15.7},
          {"xyz mean", meanSd(c.exyz).mean, 6.6},
          {"rotation max", maxOf(c.erot), 3.8},
          {"rotation mean", meanSd(c.erot).mean, 1.1},
          {"typical lag", 1e3 * c.typical_lag_s, 55.0},
      }};
    };
    const std::array<Check, 7> checks = checksOf(res), scaled_checks = checksOf(sres);
    const double stages = b.measurement_s + b.sample_age_s + b.filter_s + b.robot_s;
    // Whether what is left of the x-y mean's gap on the paper-statistics input is in the input
    // (a pure delay by the paper's lag already leaves more than the paper's mean) or in the loop.
    const double scaled_delay = meanSd(sres.paper_delay_xy).mean;
    // mean |v| / RMS(v) of the scaled input's x-y velocity over the statistics' span.
    const double scaled_ratio = inputSpeed(scaled, sres.end_s).xy_mean_abs_over_rms;
    const std::string rest =
        scaled_delay > kPaperMeanXyMm
            ? "So what is left of the means is not a plant difference: no follower with the "
              "paper's lag reaches the paper's mean on an input with its velocity SDs and this "
              "gait's waveform; the paper's mean and lag agree only on an input whose speed comes "
              "in bursts (a lower mean |v| / RMS), which Table 1 (means and SDs only) does not "
              "document, and the paper's trajectory is not available."
            : "A pure delay by the paper's lag leaves no more than the paper's mean on that input, "
              "so the input does not explain what is left of the gap: it is in the loop (the "
              "plant or the controller's settings).";
    // The trajectory this run was given, by its file name (or the shipped one's).
    const std::string& given = ctx.options().trajectory_path;
    const std::string input_name =
        "the input " + std::filesystem::path(given.empty() ? tools::kShippedTrajectory : given)
                           .filename()
                           .string();
    char fid[3000];
    std::snprintf(
        fid, sizeof fid,
        "Fidelity (the paper's coarse figures, +-30 %%): %s. What explains each part of the gap: "
        "(1) The lag (%.1f ms against 55 ms): the stages measured here are %.2f ms measurement "
        "(the paper measured about 4 ms; nothing documented in this chain gives it, so the plant "
        "has none), %.2f ms sample age, %.1f ms filter (the paper: about 15), %.1f ms robot (the "
        "paper's 16 ms robot motion latency), together %.1f ms against the paper's 35 ms; the "
        "rest, equation 1's closed loop (K_p = %.0f /s, mean K_e^T = %.2f), is %.1f ms against "
        "the 20 ms the paper's figures leave. (2) The input: this trial's velocity SD is %.2f x "
        "Table 1's on X, %.2f x on Y and %.2f x on Z; scaled to Table 1's velocity SDs (X %.2f, "
        "Y %.2f, Z %.2f, roll %.2f, pitch %.2f, yaw %.2f about each axis's linear trend), the "
        "same controller gives %s. (3) On that input a pure delay by the paper's own 55 ms "
        "leaves an x-y mean of %.2f mm (the paper's loop: 5.8 mm; that input's mean |v| / RMS "
        "is %.2f, %s's %.2f). %s",
        verdict(checks).c_str(), 1e3 * tau, 1e3 * b.measurement_s, 1e3 * b.sample_age_s,
        1e3 * b.filter_s, 1e3 * b.robot_s, 1e3 * stages, cfg.ur5.compensation.kp_translation_per_s,
        b.mean_k_e_t, 1e3 * b.rest_s, column(head, 1, 0, res.end_s).sd / kTable1[0].d[3],
        column(head, 1, 1, res.end_s).sd / kTable1[1].d[3],
        column(head, 1, 2, res.end_s).sd / kTable1[2].d[3], scale[0], scale[1], scale[2], scale[3],
        scale[4], scale[5], verdict(scaled_checks).c_str(), meanSd(sres.paper_delay_xy).mean,
        scaled_ratio, input_name.c_str(), mean_abs_over_rms, rest.c_str());
    ctx.note(fid);
  }
  ctx.note(describeControllers(cfg));
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(coarse, "UR5 compensating the replayed head motion: Fig. 8, errors and lag", 0.0,
                   &petmoco::experiment::runCoarse)
