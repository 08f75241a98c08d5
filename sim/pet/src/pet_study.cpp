// SPDX-License-Identifier: MIT
// PET list-mode experiment logic.
#include "petmoco/pet/pet_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "petmoco/error.hpp"

namespace petmoco::pet {
namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

PetImage reconstruct(const std::string& name, const std::vector<imaging::Lor>& lors,
                     const PetStudyConfig& config, const imaging::Volume& sensitivity) {
  PetImage img;
  img.name = name;
  img.events = lors.size();
  const auto start = Clock::now();
  img.volume = imaging::reconstructMlem(lors, config.grid, config.mlem, &sensitivity, &img.mlem);
  img.reconstruction_s = seconds(Clock::now() - start);
  if (!config.events.points.empty()) {
    img.point = imaging::pointSourceFwhm(img.volume, config.events.points.front().center_helmet_mm,
                                         config.search_radius_mm);
  }
  if (!config.events.lines.empty()) {
    const LineSource& l = config.events.lines.front();
    const double z0 = std::min(l.a_helmet_mm.z(), l.b_helmet_mm.z());
    const double z1 = std::max(l.a_helmet_mm.z(), l.b_helmet_mm.z());
    const double inset = 0.25 * (z1 - z0);  // away from the ends
    img.line = imaging::lineSourceFwhm(img.volume, l.a_helmet_mm.head<2>(), z0 + inset, z1 - inset,
                                       config.search_radius_mm);
  }
  return img;
}

std::vector<kin::Pose> samplePoses(const imaging::PoseTrack& track, std::int64_t t0,
                                   std::int64_t t1, int n) {
  std::vector<kin::Pose> poses;
  for (int k = 0; k < n; ++k) {
    const double s = (k + 0.5) / n;
    poses.push_back(
        track.at(t0 + static_cast<std::int64_t>(std::llround(s * static_cast<double>(t1 - t0)))));
  }
  return poses;
}

}  // namespace

EventGeneratorConfig PetStudyConfig::defaultEvents() {
  EventGeneratorConfig e;
  e.points = {PointSource{Eigen::Vector3d(3.0, -2.0, 2.0), 1.0}};
  e.lines = {LineSource{Eigen::Vector3d(-6.0, 5.0, -8.0), Eigen::Vector3d(-6.0, 5.0, 8.0), 1.0}};
  e.decays_per_s = 2e4;
  return e;
}

PetStudyResult runPet(const RecordedMotion& motion, const PetStudyConfig& config) {
  config.events.validate();
  config.grid.validate();
  if (motion.truth.empty()) throw ConfigError("pet: the motion has no truth samples");
  if (!config.measured_is_truth && motion.measured.empty()) {
    throw ConfigError("pet: the motion has no measured samples");
  }
  if (config.sensitivity_poses < 1 || config.sensitivity_poses > 100000) {
    throw ConfigError("pet: sensitivity_poses must be in 1..100000");
  }
  if (!(config.search_radius_mm > 0.0 && config.search_radius_mm <= 1000.0)) {
    throw ConfigError("pet: search_radius_mm must be in (0, 1000] mm");
  }
  const imaging::PoseTrack& measured = config.measured_is_truth ? motion.truth : motion.measured;
  std::int64_t t0 = std::max(motion.truth.frontTime(), measured.frontTime());
  std::int64_t t1 = std::min(motion.truth.backTime(), measured.backTime());
  if (config.end_s > config.start_s) {
    t0 = std::max(t0, static_cast<std::int64_t>(std::llround(config.start_s * 1e9)));
    t1 = std::min(t1, static_cast<std::int64_t>(std::llround(config.end_s * 1e9)));
  }
  if (t1 <= t0) throw ConfigError("pet: empty interval");
  PetStudyResult r;
  r.duration_s = static_cast<double>(t1 - t0) * 1e-9;

  // Static truth: the head held at its first pose for the same time.
  imaging::PoseTrack still;
  still.push(t0, motion.truth.at(t0));
  const std::vector<imaging::LorEvent> static_events = generateEvents(config.events, still, t0, t1);
  const std::vector<imaging::LorEvent> moving_events =
      generateEvents(config.events, motion.truth, t0, t1);

  // The static image is expressed in the head frame too (the first pose is near identity, but
  // not exactly, in a closed-loop run).
  imaging::PoseTrack still_measured;
  still_measured.push(t0, motion.truth.at(t0));
  const imaging::LorCorrector static_corrector(config.events.scanner, still_measured);
  std::vector<imaging::Lor> lors(static_events.size());
  static_corrector.correct(static_events.data(), static_events.size(), lors.data());
  const imaging::Volume sens_still =
      imaging::sensitivityImage(config.grid, config.events.scanner, {motion.truth.at(t0)});
  r.static_image = reconstruct("static", lors, config, sens_still);

  const imaging::LorCorrector corrector(config.events.scanner, measured);
  lors.resize(moving_events.size());
  corrector.uncorrected(moving_events.data(), moving_events.size(), lors.data());
  const imaging::Volume sens_ring =
      imaging::sensitivityImage(config.grid, config.events.scanner, {kin::Pose::identity()});
  r.uncorrected = reconstruct("uncorrected", lors, config, sens_ring);

  const auto c_start = Clock::now();
  const imaging::LorCorrectionStats cs =
      corrector.correct(moving_events.data(), moving_events.size(), lors.data());
  r.correction_s = seconds(Clock::now() - c_start);
  r.correction_events_per_s =
      r.correction_s > 0.0 ? static_cast<double>(moving_events.size()) / r.correction_s : 0.0;
  r.outside_track = cs.outside_track;
  const imaging::Volume sens_moving = imaging::sensitivityImage(
      config.grid, config.events.scanner, samplePoses(measured, t0, t1, config.sensitivity_poses));
  r.corrected = reconstruct("corrected", lors, config, sens_moving);
  return r;
}

}  // namespace petmoco::pet
