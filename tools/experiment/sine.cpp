// SPDX-License-Identifier: MIT
// sine: the UR3 moves the helmet with a 2 Hz sine, the UR5 holds still; the strings' measured
// displacement and velocity against the UR3's (the paper's Fig. 5, section "Head Measurement
// Accuracy and Latency").
#include <cmath>

#include "analysis.hpp"
#include "lab_run.hpp"
#include "petmoco/app/run_log.hpp"
#include "plot.hpp"
#include "poses.hpp"

namespace petmoco::experiment {
namespace {

constexpr double kSkipS = 1.0;  // left out of the statistics

int axisIndex(char a) { return a == 'x' ? 0 : a == 'y' ? 1 : 2; }

void runSine(Context& ctx) {
  const Options& o = ctx.options();
  const double duration = o.duration_s > 0 ? o.duration_s : 4.0;
  const int ax = axisIndex(o.sine_axis);
  const double A = o.sine_amplitude_mm;
  const motion::Trajectory head = sineTrajectory(o, duration + 0.5);
  cosim::LabConfig cfg = labConfig(o, head);
  cfg.compensate = false;  // "the other components of our system were inactive"
  const LabSeries s = runLab(ctx, cfg, duration);

  // The UR3's motion (its own stream, the helmet's start frame): the reference.
  Signal ref_pos, ref_vel;
  const PoseSample& u0 = s.helmet_ur3.front();
  for (const PoseSample& u : s.helmet_ur3) {
    ref_pos.t.push_back(u.t);
    ref_pos.x.push_back(displacementMm(u, u0)[ax]);
    ref_pos.dx.push_back(velocityMm(u, u0)[ax]);
    ref_vel.t.push_back(u.t);
    ref_vel.x.push_back(velocityMm(u, u0)[ax]);
  }
  // The strings' measurement (the ring frame is the helmet's start frame: the UR5 is still).
  std::vector<double> t, pos, vel, filt, truth;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] < kSkipS || !s.fk_ok[i]) continue;
    t.push_back(s.t[i]);
    pos.push_back(s.fk[i].translation_mm[ax]);
    vel.push_back(s.twist[i][ax]);
    filt.push_back(s.exd[i][ax]);
    truth.push_back(s.truth[i].translation_mm[ax]);
  }
  const ShiftFit lat = fitShift(t, pos, ref_pos, -0.02, 0.05);
  const MeanSd vel_err = residual(t, vel, ref_vel, lat.tau_s);
  const ShiftFit filt_fit = fitShift(t, filt, ref_vel, -0.02, 0.08);
  // Against the plant's truth (simulation only): the measurement's own error and delay.
  Signal truth_sig;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    truth_sig.t.push_back(s.t[i]);
    truth_sig.x.push_back(s.truth[i].translation_mm[ax]);
    truth_sig.dx.push_back(s.truth_twist[i][ax]);
  }
  const ShiftFit lat_truth = fitShift(t, pos, truth_sig, -0.02, 0.05);

  // Figure data.
  {
    app::CsvFile f(ctx.path("sine_figure.csv"),
                   "t_s,ur3_mm,strings_mm,error_mm,ur3_mm_s,strings_mm_s,error_mm_s,filtered_mm_s,"
                   "filtered_error_mm_s");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const double rp = ref_pos.at(t[i] - lat.tau_s);
      const double rv = ref_vel.at(t[i] - lat.tau_s);
      const double rf = ref_vel.at(t[i] - filt_fit.tau_s);
      f.row("%.6f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f", t[i], ref_pos.at(t[i]), pos[i],
            pos[i] - rp, ref_vel.at(t[i]), vel[i], vel[i] - rv, filt[i], filt[i] - rf);
    }
    f.close();
  }

  Report& r = ctx.report();
  const std::string method_lat =
      "least-squares time shift of the strings' displacement onto the UR3's reported one "
      "(1 kHz against the UR3's 125 Hz stream, Hermite interpolation), t >= 1 s";
  r.metric({"measurement latency", "ms", 1e3 * lat.tau_s, NAN, 4.0, NAN, method_lat});
  r.metric({"position error after latency correction", "mm", lat.abs_error.mean, lat.abs_error.sd,
            0.19, 0.09, "|strings - UR3(t - latency)|, mean ± SD"});
  r.metric({"velocity error, raw", "mm/s", vel_err.mean, vel_err.sd, 12.0, 13.0,
            "|edge-timing velocity through the Jacobian - UR3 TCP speed(t - latency)|"});
  r.metric({"velocity error, filtered", "mm/s", filt_fit.abs_error.mean, filt_fit.abs_error.sd,
            11.0, 12.0, "the 30-sample moving average, after its own fitted latency"});
  r.metric({"filter latency", "ms", 1e3 * (filt_fit.tau_s - lat.tau_s), NAN, 15.0, NAN,
            "fitted latency of the filtered velocity minus the measurement latency (the paper: "
            "about 15 ms)"});
  r.metric({"latency against the plant's truth", "ms", 1e3 * lat_truth.tau_s, NAN, NAN, NAN,
            "simulation only: the strings against the exact helmet pose"});
  r.metric({"position error against the plant's truth", "mm", lat_truth.abs_error.mean,
            lat_truth.abs_error.sd, NAN, NAN, "simulation only: quantization of 1/60 mm counts"});
  r.figure(
      {"Fig. 5: dynamic position and velocity measurements of the string encoder system "
       "against the actual UR3 motion, 2 Hz sine: (a) displacement (latency around 4 ms), "
       "(d) difference after latency correction 0.19 ± 0.09 mm, (b, e) velocity, error "
       "12 ± 13 mm/s, (c, f) filtered velocity, error 11 ± 12 mm/s",
       plot(ctx, "sine", "sine.png"),
       "This run: UR3 vs strings, displacement, velocity and filtered velocity, with the "
       "differences after latency correction"});
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "Sine: %.1f mm at %.2f Hz along the helmet's %c axis (the paper gives neither "
                "amplitude nor axis), faded in over %.1f s; statistics from t = %.0f s.",
                A, o.sine_frequency_hz, o.sine_axis, kSineFadeS, kSkipS);
  ctx.note(buf);
  ctx.note(
      "Measurement latency: the snapshot-to-stamp time of a board read on the 100 Mb/s link "
      "(the request's and the reply's wire time; the host stamps the sample at the reply's "
      "arrival). No documented part of the chain gives the paper's 4 ms; how the paper "
      "time-stamped its two signals is not described (docs/experiments.md, \"Measurement "
      "latency\").");
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(sine, "UR3 2 Hz sine, UR5 still: measurement latency and error (Fig. 5)", 4.0,
                   &petmoco::experiment::runSine)
