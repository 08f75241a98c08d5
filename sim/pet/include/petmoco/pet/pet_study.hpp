// SPDX-License-Identifier: MIT
// The list-mode PET experiment over a recorded motion: events from sources fixed in the head,
// imaged static, uncorrected and corrected with the encoder-measured pose.
#pragma once

#include <string>
#include <vector>

#include "petmoco/imaging/fwhm.hpp"
#include "petmoco/imaging/lor_correction.hpp"
#include "petmoco/imaging/mlem.hpp"
#include "petmoco/pet/event_generator.hpp"
#include "petmoco/pet/recorded_motion.hpp"

namespace petmoco::pet {

/// Settings of runPet(). Defaults: docs/imaging.md ("PET experiment").
struct PetStudyConfig {
  /// Scanner, sources, decay rate, physics. The default sources: a point at (3, -2, 2) mm and a
  /// line along z at (x, y) = (-6, 5) mm from z = -8 to 8 mm, both in the head frame, equal
  /// weights.
  EventGeneratorConfig events = defaultEvents();
  /// 48 x 48 x 36 mm at 0.5 mm, centred on the head origin: room for the uncorrected smear of a
  /// closed-loop run (relative motion within about +-15 mm).
  imaging::VoxelGrid grid{96, 96, 72, 0.5, Eigen::Vector3d::Zero()};
  imaging::MlemOptions mlem{10};
  /// Correct with the true pose instead of the measured one.
  bool measured_is_truth = false;
  /// The FWHM profiles go through the brightest voxel within this distance of each source (mm).
  /// Below half the sources' 11.4 mm separation, so that the line's profile cannot land on the
  /// point source (which is brighter in the slices summed for the line).
  double search_radius_mm = 5.0;
  /// Poses averaged into the moving sensitivity image.
  int sensitivity_poses = 200;
  double start_s = 0.0;  ///< interval of the motion (s); end <= start: all of it
  double end_s = 0.0;

  static EventGeneratorConfig defaultEvents();
};

/// One reconstructed image and its figures.
struct PetImage {
  std::string name;  ///< "static", "uncorrected", "corrected"
  imaging::Volume volume;
  imaging::Fwhm3 point;  ///< point-source FWHM (x, y, z) and peak
  imaging::Fwhm3 line;   ///< line-source transverse FWHM (x, y)
  imaging::MlemStats mlem;
  double reconstruction_s = 0.0;  ///< wall time of the MLEM
  std::size_t events = 0;
};

struct PetStudyResult {
  PetImage static_image;  ///< the head held still at the start pose
  PetImage uncorrected;   ///< moving head, LORs left in the ring frame
  PetImage corrected;     ///< moving head, every LOR moved into the head frame at its time
  double duration_s = 0.0;
  double correction_s = 0.0;  ///< wall time of LorCorrector::correct
  double correction_events_per_s = 0.0;
  std::size_t outside_track = 0;
};

/// Runs the experiment. The static image uses the same duration, rate and seed with the head
/// held at the motion's first true pose. @throws petmoco::ConfigError for an invalid config or
/// an empty motion.
PetStudyResult runPet(const RecordedMotion& motion, const PetStudyConfig& config);

}  // namespace petmoco::pet
