// SPDX-License-Identifier: MIT
// calibration: kinematic calibration in the loop. The plant's string geometry is perturbed
// (sigma 0.5 mm per point); the UR3 takes the helmet through still poses while the UR5 holds the
// ring; the robots' relative poses and the counts read there make a calibration log;
// petmoco-calibrate's fit and report; then `fine` with the nominal and the calibrated geometry.
#include "petmoco/kin/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "calibration_report.hpp"
#include "imaging_run.hpp"
#include "petmoco/app/run_log.hpp"
#include "petmoco/kin/calibration_log.hpp"
#include "plot.hpp"

namespace petmoco::experiment {
namespace {

using imaging::DetectorKind;
using pet::Reconstruction;

constexpr double kMoveS = 1.0;    // minimum-jerk move between poses
constexpr double kDwellS = 0.6;   // still at each pose; sampled 0.1 s before the dwell ends
constexpr double kPoseMm = 15.0;  // poses uniform in +-15 mm
constexpr double kPoseDeg = 8.0;  //              and +-8 deg

/// Minimum-jerk blend s(u), its derivative and second derivative (per unit u).
void minimumJerk(double u, double& s, double& ds, double& dds) {
  const double u2 = u * u, u3 = u2 * u;
  s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  ds = 30.0 * u2 * (1.0 - 2.0 * u + u2);
  dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2);
}

/// The calibration motion: from the start pose to each target and rest there.
motion::Trajectory calibrationMotion(const std::vector<kin::Vector6>& targets, double rate_hz) {
  const double leg = kMoveS + kDwellS;
  const double duration = leg * static_cast<double>(targets.size());
  return synthetic(rate_hz, duration, [&](double t, double* pos, double* vel, double* acc) {
    const auto k = std::min(static_cast<std::size_t>(t / leg), targets.size() - 1);
    const kin::Vector6 from = k == 0 ? kin::Vector6::Zero() : targets[k - 1];
    const kin::Vector6& to = targets[k];
    const double local = t - leg * static_cast<double>(k);
    double s = 1.0, ds = 0.0, dds = 0.0;
    if (local < kMoveS) minimumJerk(local / kMoveS, s, ds, dds);
    for (int i = 0; i < 6; ++i) {
      pos[i] = from(i) + s * (to(i) - from(i));
      vel[i] = ds / kMoveS * (to(i) - from(i));
      acc[i] = dds / (kMoveS * kMoveS) * (to(i) - from(i));
    }
  });
}

/// The robots' view of the relative pose at time t: the ring from the UR5's report, the helmet
/// from the UR3's (its base placed in the world), T_ring_helmet = T_world_ring^-1 T_world_helmet.
kin::Pose robotRelativePose(const LabSeries& s, double t) {
  const auto nearest = [t](const std::vector<PoseSample>& v) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      if (std::abs(v[i].t - t) < std::abs(v[best].t - t)) best = i;
    }
    return v[best];
  };
  const PoseSample ring = nearest(s.ring);
  const PoseSample helmet = nearest(s.helmet_ur3);
  Eigen::Isometry3d T_world_ring = Eigen::Isometry3d::Identity();
  T_world_ring.linear() = ring.R;
  T_world_ring.translation() = ring.p;
  Eigen::Isometry3d T_ur3_helmet = Eigen::Isometry3d::Identity();
  T_ur3_helmet.linear() = helmet.R;
  T_ur3_helmet.translation() = helmet.p;
  const Eigen::Isometry3d T = T_world_ring.inverse() * s.frames.T_world_ur3 * T_ur3_helmet;
  kin::Pose p;
  p.translation_mm = 1e3 * T.translation();
  p.rotation = T.linear();
  return p;
}

void runCalibration(Context& ctx) {
  const Options& o = ctx.options();
  // Poses: as many as fit the duration, at least the 30 petmoco-calibrate asks for (default 40
  // poses, 64 s).
  int poses = 40;
  if (o.duration_s > 0.0) poses = std::max(30, static_cast<int>(o.duration_s / (kMoveS + kDwellS)));
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> mm(-kPoseMm, kPoseMm), deg(-kPoseDeg, kPoseDeg);
  std::vector<kin::Vector6> targets;
  for (int k = 0; k < poses; ++k)
    targets.push_back(
        (kin::Vector6() << mm(rng), mm(rng), mm(rng), deg(rng), deg(rng), deg(rng)).finished());

  cosim::LabConfig cfg = labConfig(o, calibrationMotion(targets, o.replay_rate_hz));
  const kin::StringPlatform nominal = cfg.platform;
  pet::StringGeometryError error;
  error.point_sigma_mm = 0.5;  // the perturbation
  error.seed = o.seed;
  const kin::StringPlatform truth = pet::perturbGeometry(nominal, error);
  cfg.plant_platform = truth;
  cfg.compensate = false;  // the UR5 holds the ring; the UR3 moves the helmet
  const double duration = (kMoveS + kDwellS) * poses;
  ctx.progress("calibration: recording " + std::to_string(poses) + " poses");
  const LabSeries s = runLab(ctx, cfg, duration);

  kin::CalibrationLog log;
  log.source = "petmoco-experiment calibration (simulation), seed " + std::to_string(o.seed) +
               ", plant geometry perturbed by sigma 0.5 mm";
  for (int k = 0; k < poses; ++k) {
    const double t = (kMoveS + kDwellS) * (k + 1) - 0.1;
    std::size_t i = 0;
    while (i + 1 < s.t.size() && s.t[i] < t) ++i;
    kin::CalibrationLogEntry e;
    e.pose = k;
    e.t_s = s.t[i];
    e.sample.T_ring_helmet = robotRelativePose(s, s.t[i]);
    e.sample.counts = s.counts[i];
    log.entries.push_back(e);
  }
  log.save(ctx.path("calibration_log.csv"));
  const kin::CalibrationResult cal = kin::calibrate(nominal, log.samples());
  const calibrate::Report report =
      calibrate::makeReport(nominal, log, cal, ctx.path("calibration_log.csv"));
  calibrate::writeText(ctx.path("calibration_report.md"), calibrate::toMarkdown(report));
  calibrate::writeText(ctx.path("calibration_report.json"), calibrate::toJson(report));
  if (cal.converged) cal.platform.save(ctx.path("calibrated.cfg"));

  // How close the fit came to the plant's truth (simulation only).
  double worst_point = 0.0, worst_before = 0.0;
  for (int i = 0; i < kin::kNumStrings; ++i) {
    worst_point =
        std::max({worst_point, (cal.platform.spec(i).b_ring_mm - truth.spec(i).b_ring_mm).norm(),
                  (cal.platform.spec(i).p_helmet_mm - truth.spec(i).p_helmet_mm).norm()});
    worst_before =
        std::max({worst_before, (nominal.spec(i).b_ring_mm - truth.spec(i).b_ring_mm).norm(),
                  (nominal.spec(i).p_helmet_mm - truth.spec(i).p_helmet_mm).norm()});
  }
  double sigma_max = 0.0;
  for (const kin::StringCalibration& q : cal.strings) {
    sigma_max =
        std::max({sigma_max, q.b_sigma_mm.maxCoeff(), q.p_sigma_mm.maxCoeff(), q.offset_sigma_mm});
  }
  Report& r = ctx.report();
  r.metric({"poses used", "", static_cast<double>(report.poses), NAN, NAN, NAN,
            "still poses in +-15 mm / +-8 deg, robots' relative pose and counts 0.1 s before each "
            "move"});
  r.metric({"string length residual RMS, nominal geometry", "mm", report.rms_before_mm, NAN, NAN,
            NAN, "over the logged poses"});
  r.metric({"string length residual RMS, calibrated", "mm", report.rms_after_mm, NAN, NAN, NAN,
            "(1/60)/sqrt(12) = 0.0048 mm is the quantisation floor"});
  r.metric({"FK position error against the robots, nominal", "mm",
            report.fk_before.translation_rms_mm, NAN, NAN, NAN, "RMS over the logged poses"});
  r.metric({"FK position error against the robots, calibrated", "mm",
            report.fk_after.translation_rms_mm, NAN, NAN, NAN, "RMS over the logged poses"});
  r.metric({"largest parameter standard deviation", "mm", sigma_max, NAN, NAN, NAN,
            "from s^2 (J^T J)^-1 (calibration_report.md has every one)"});
  r.metric({"largest point error against the plant's truth, nominal", "mm", worst_before, NAN, NAN,
            NAN, "simulation only: |b_i - b_i,true|, |p_i - p_i,true|"});
  r.metric({"largest point error against the plant's truth, calibrated", "mm", worst_point, NAN,
            NAN, NAN, "simulation only"});
  if (!cal.converged) ctx.note("The calibration did not converge; the fine runs use it anyway.");
  ctx.note(
      "The same fit from the command line: petmoco-calibrate --log calibration_log.csv "
      "--out calibrated.cfg (report: calibration_report.md / .json here).");

  // fine with the nominal and the calibrated geometry, same plant, same trajectory.
  // --duration sets both the calibration motion (above) and the fine runs, which are at most the
  // head trajectory's length (0: all of it).
  double head_s = 0.0;  // becomes the trajectory's length
  headTrajectory(ctx, &head_s);
  const double fine_s = o.duration_s > 0.0 ? std::min(o.duration_s, head_s) : 0.0;
  const auto fineWith = [&](const kin::StringPlatform& host, const std::string& name) {
    double d = fine_s;
    ctx.progress("calibration: fine with the " + name + " geometry");
    const LabSeries run = runClosedLoop(ctx, error, &d, &host);
    const pet::RecordedMotion motion = recordedMotion(run);
    pet::FineConfig fc;
    fc.mock_pet.seed = o.seed;
    fc.detectors = {DetectorKind::kTrailEnd, DetectorKind::kTrailFit};
    const pet::FineResult all = pet::runFine(motion, fc);
    pet::FineConfig ideal = fc;
    pet::makeCameraIdeal(ideal);
    pet::makeTimingIdeal(ideal);
    ideal.detectors = {DetectorKind::kTrailFit};
    ideal.reconstructions = {Reconstruction::kPerDot};
    const pet::FineResult strings_only = pet::runFine(motion, ideal);
    writeFineSeries(ctx, all, "calibration_fine_" + name);
    const pet::FineSeries& ours = *all.find(DetectorKind::kTrailFit, Reconstruction::kPerDot);
    const pet::FineSeries& paper =
        *all.find(DetectorKind::kTrailEnd, Reconstruction::kRingThenCorrect);
    r.metric({"fine residual, ours, " + name + " geometry", "mm", ours.residual.mean,
              ours.residual.sd, NAN, NAN,
              "trail fit + per dot; the goal: <= 0.2 mm with the calibrated geometry"});
    r.metric({"fine residual, paper's pipeline, " + name + " geometry", "mm", paper.residual.mean,
              paper.residual.sd, 0.51, 0.28, "trail end + ring then correct"});
    r.metric({"fine residual, strings alone, " + name + " geometry", "mm",
              strings_only.series.front().residual.mean, strings_only.series.front().residual.sd,
              NAN, NAN, "ideal camera and timing: the measurement's own share"});
    r.metric({"fine residual 95th percentile, ours, " + name + " geometry", "mm", ours.residual.p95,
              NAN, NAN, NAN, ""});
  };
  fineWith(nominal, "nominal");
  if (cal.converged) fineWith(cal.platform, "calibrated");
  r.figure({"No figure in the paper (it names calibration as future work for the 0.5 mm goal)",
            plot(ctx, "calibration", "calibration.png"),
            "This run: the fine residual over time (ours and the paper's pipeline) with the "
            "nominal and the calibrated geometry"});
}

}  // namespace
}  // namespace petmoco::experiment

PETMOCO_EXPERIMENT(
    calibration,
    "Kinematic calibration from robot poses, then fine with nominal vs calibrated geometry", 0.0,
    &petmoco::experiment::runCalibration)
