// SPDX-License-Identifier: MIT
// coarse: the UR5 compensates while the UR3 replays the head trajectory (the paper's section
// "Coarse Motion Correction" and Fig. 8): tracking error, lag, clearance.
#include "coarse.hpp"

#include <cmath>
#include <cstdio>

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
  for (std::size_t i = 0; i < s.t.size(); ++i) {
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
    for (std::size_t i = 0; i < s.t.size(); ++i) {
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
  for (double c : s.clearance_mm) {
    if (std::isfinite(c)) res.clearance_mm.push_back(c);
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
            "helmet-ring clearance of the safety monitor, every UR5 cycle"});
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
  for (const std::string& stop : s.stops) ctx.note("Safety stop: " + stop);
  // Fidelity against the paper's coarse figures (issue: within +-30 %, or the documented plant
  // difference that explains the gap). The inputs differ in speed, so the mean errors are also
  // compared per unit of input speed: mean error / (typical lag x RMS desired speed), the RMS
  // from the trajectory's own velocity columns (t >= 1 s) and, for the paper, from Table 1's D
  // rows (mean^2 + SD^2). A follower that is a pure delay by the lag gives mean|v| / RMS(v) there.
  double sum_xy = 0.0, sum_xyz = 0.0, sum_rot = 0.0, sum_abs_xy = 0.0;
  std::size_t n_d = 0;
  for (const auto& x : head.samples) {
    if (x.t < kSkipS || x.t > duration) continue;
    const double vxy = x.velocity[0] * x.velocity[0] + x.velocity[1] * x.velocity[1];
    sum_abs_xy += std::sqrt(vxy);
    sum_xy += vxy;
    sum_xyz += vxy + x.velocity[2] * x.velocity[2];
    sum_rot += x.velocity[3] * x.velocity[3] + x.velocity[4] * x.velocity[4] +
               x.velocity[5] * x.velocity[5];
    ++n_d;
  }
  const double nd = static_cast<double>(std::max<std::size_t>(n_d, 1));
  const double rms_xy = std::sqrt(sum_xy / nd), rms_xyz = std::sqrt(sum_xyz / nd);
  const double rms_rot = std::sqrt(sum_rot / nd);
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
  {
    struct Check {
      const char* name;
      double run, paper;
    };
    const Check checks[] = {
        {"x-y max", maxOf(exy), 14.5},      {"x-y mean", meanSd(exy).mean, 5.8},
        {"xyz max", maxOf(exyz), 15.7},     {"xyz mean", meanSd(exyz).mean, 6.6},
        {"rotation max", maxOf(erot), 3.8}, {"rotation mean", meanSd(erot).mean, 1.1},
        {"typical lag", 1e3 * tau, 55.0},
    };
    std::string within, outside;
    for (const Check& c : checks) {
      char item[80];
      std::snprintf(item, sizeof item, "%s %+.0f %%", c.name, 100.0 * (c.run / c.paper - 1.0));
      std::string& list = std::fabs(c.run / c.paper - 1.0) <= 0.30 ? within : outside;
      list += (list.empty() ? "" : ", ") + std::string(item);
    }
    const double dev[3] = {norm_xy / paper_xy - 1.0, norm_xyz / paper_xyz - 1.0,
                           norm_rot / paper_rot - 1.0};
    // What explains the gap of the means (evidence from this run): a pure delay by the paper's
    // own typical lag on this input, and the delay that leaves the paper's mean here.
    const double mean_xy = meanSd(exy).mean, delay_mean = meanSd(res.delay_xy).mean;
    const double paper_delay_mean = meanSd(res.paper_delay_xy).mean;
    char fid[1600];
    std::snprintf(
        fid, sizeof fid,
        "Fidelity (the paper's coarse figures, +-30 %%): within: %s; outside: %s. Per "
        "unit of input speed (mean error / (lag x RMS desired speed): this input's RMS "
        "x-y speed is %.0f mm/s, the paper's %.0f mm/s) the mean errors deviate by "
        "%+.0f %% (x-y), %+.0f %% (xyz), %+.0f %% (rotation) from the paper's. What explains "
        "the gap of the means is the input, not a plant difference: on this trajectory a pure "
        "delay by the paper's own 55 ms typical lag leaves an x-y mean of %.2f mm and a max of "
        "%.1f mm (the paper's loop: 5.8 / 14.5 mm), and the paper's 5.8 mm mean is what a "
        "%.0f ms delay leaves here. This run's loop leaves %.2f mm at a lag of %.1f ms, %.2f "
        "times what a pure delay by that lag leaves (%.2f mm): it behaves as a delay. The "
        "paper's mean and lag agree with each other only on an input whose mean x-y speed is "
        "about 5.8 mm / 55 ms = 105 mm/s or less; this input's is %.0f mm/s (mean |v| / RMS = "
        "%.2f). The paper's trajectory is not available, and Table 1 gives only its RMS.",
        within.empty() ? "none" : within.c_str(), outside.empty() ? "none" : outside.c_str(),
        rms_xy, paperRmsVelocity(0, 1), 100.0 * dev[0], 100.0 * dev[1], 100.0 * dev[2],
        paper_delay_mean, maxOf(res.paper_delay_xy), 1e3 * res.paper_mean_delay_s, mean_xy,
        1e3 * tau, mean_xy / delay_mean, delay_mean, sum_abs_xy / nd, sum_abs_xy / nd / rms_xy);
    ctx.note(fid);
  }
  ctx.note(describeControllers(cfg));
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(coarse, "UR5 compensating the replayed head motion: Fig. 8, errors and lag", 0.0,
                   &petmoco::experiment::runCoarse)
