// SPDX-License-Identifier: MIT
// The paper's fine-correction experiment over a recorded motion: the mock PET photographs the
// true motion, the host detects the dots, reconstructs the source and corrects it with the
// encoder-measured pose; the residual is how far the corrected source moves. Plus the error
// budget, each term measured with the other sources switched off.
#pragma once

#include <string>
#include <vector>

#include "petmoco/imaging/optical_setup.hpp"
#include "petmoco/imaging/spot_detection.hpp"
#include "petmoco/pet/mock_pet.hpp"
#include "petmoco/pet/recorded_motion.hpp"

namespace petmoco::pet {

/// How the four dots become one corrected source position.
enum class Reconstruction {
  /// The paper's: intersect the lines x1-x3 and x2-x4 in the ring frame, then express the point
  /// in the helmet frame with the pose measured at the group's time (the mean of the four dots'
  /// times).
  kRingThenCorrect,
  /// Each dot into the helmet frame with the pose measured at its own time, then intersect
  /// (the list-mode way; it does not care that free-running cameras expose at different times).
  kPerDot,
};
std::string toString(Reconstruction r);

/// Settings of runFine().
struct FineConfig {
  MockPetConfig mock_pet;  ///< the physical mock PET (optics, cameras, time stamps)
  /// What the host believes the optics to be (the reconstruction's screens).
  imaging::OpticalSetup host_optics = imaging::OpticalSetup::paperLayout();
  std::vector<imaging::DetectorKind> detectors{imaging::DetectorKind::kTrailEnd,
                                               imaging::DetectorKind::kCentroid,
                                               imaging::DetectorKind::kTrailFit};
  std::vector<Reconstruction> reconstructions{Reconstruction::kRingThenCorrect,
                                              Reconstruction::kPerDot};
  imaging::DetectorOptions detector_options;
  /// Correct with the true pose instead of the measured one (the budget's "strings off").
  bool measured_is_truth = false;
  /// Interval of the motion to photograph (s, in the motion's clock); end <= start means all of it.
  double start_s = 0.0;
  double end_s = 0.0;
  /// The mock PET starts this long before the motion, while everything rests at the first pose
  /// (true and measured): the residual's "starting position" is then taken at rest, as before the
  /// paper's run, and the trail-end detector has a previous detection when the motion starts.
  /// Groups before the motion count for the reference only, not for the statistics.
  double rest_before_s = 0.5;
};

/// Summary statistics of a series (mm).
struct Stats {
  int n = 0;
  double mean = 0.0, sd = 0.0, rms = 0.0, median = 0.0, p95 = 0.0, max = 0.0;
  static Stats of(std::vector<double> values);
};

/// One reconstructed group of four frames.
struct FineSample {
  double t_s = 0.0;      ///< the group's time (mean of its four dots' times, motion clock)
  bool ok = false;       ///< all four dots found and the lines not parallel
  bool at_rest = false;  ///< before the motion (rest_before_s): a reference, not in the statistics
  /// The paper's figure: |p_H(t) - p_H(first group)|, the corrected source's distance from its
  /// starting position.
  double residual_mm = 0.0;
  double error_mm = 0.0;   ///< |p_H(t) - the true source| (simulation only)
  double motion_mm = 0.0;  ///< |p_R(t) - p_R(first)|: how far the source moved in the ring frame
  double gap_mm = 0.0;     ///< distance between the two reconstructed lines
  Eigen::Vector3d p_helmet_mm = Eigen::Vector3d::Zero();
};

/// The series of one detector and reconstruction.
struct FineSeries {
  imaging::DetectorKind detector = imaging::DetectorKind::kTrailEnd;
  Reconstruction reconstruction = Reconstruction::kRingThenCorrect;
  std::vector<FineSample> samples;
  Stats residual;            ///< of residual_mm over the ok samples
  Stats error;               ///< of error_mm
  Stats motion;              ///< of motion_mm
  int missing = 0;           ///< groups without a result
  std::string name() const;  ///< e.g. "trail_end/ring_then_correct"
};

struct FineResult {
  std::vector<FineSeries> series;  ///< one per (detector, reconstruction), in config order
  int frames = 0;
  int groups = 0;
  double render_s = 0.0;  ///< wall time spent rendering frames
  double detect_s = 0.0;  ///< wall time spent detecting
  const FineSeries* find(imaging::DetectorKind d, Reconstruction r) const;
};

/// Runs the mock PET over the motion and every (detector, reconstruction) on the same frames.
/// @throws petmoco::ConfigError for an invalid config or a motion without measured samples.
FineResult runFine(const RecordedMotion& motion, const FineConfig& config);

/// Switches the camera's errors off: no exposure (a still dot), real-valued pixels a quarter as
/// wide (the sensor four times as many, same field), no noise, no whole-pixel rounding.
void makeCameraIdeal(FineConfig& config);
/// Switches the timing errors off: synchronised cameras, exact time stamps.
void makeTimingIdeal(FineConfig& config);

/// One line of the error budget.
struct BudgetTerm {
  std::string
      name;  ///< "all", "strings", "camera quantisation", "trail detection", "timing", "none"
  std::string what;  ///< what is switched on
  FineSeries series;
};

/// The error budget of one pipeline: `all_on` as given, then each source alone with the others
/// switched off, and all off (which must give zero: the pipeline itself is exact).
///  - strings: the measured pose; ideal camera; ideal timing.
///  - camera quantisation: true pose; no exposure (a still dot); the camera's pixels, integer
///    values, noise and whole-pixel rounding as in all_on; ideal timing.
///  - trail detection: true pose; the exposure of all_on; real-valued pixels a quarter as wide,
///    no noise, no rounding; ideal timing.
///  - timing: true pose; ideal camera; the time stamps (offset, jitter) and camera phases of
///  all_on.
/// Ideal camera: no exposure, real-valued quarter pixels, no noise; ideal timing: synchronised
/// cameras, exact time stamps.
std::vector<BudgetTerm> fineErrorBudget(const RecordedMotion& motion, const FineConfig& all_on,
                                        imaging::DetectorKind detector,
                                        Reconstruction reconstruction);

}  // namespace petmoco::pet
