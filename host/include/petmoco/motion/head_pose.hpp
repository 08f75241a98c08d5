// SPDX-License-Identifier: MIT
// The paper's head-pose method: head centre and orientation from markers, Euler ZYX, SG
// derivatives.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "petmoco/motion/markers.hpp"
#include "petmoco/motion/trajectory.hpp"

namespace petmoco::motion {

/// Which head markers define the head frame (docs/headmotion.md says what each one does).
enum class HeadMarkerSet {
  kAuto,          ///< The first of the sets below whose markers are all present.
  kFourMarker,    ///< LFHD, RFHD, LBHD, RBHD (Plug-in Gait; the paper's LEYE, REYE, LEAR, REAR).
  kTemplesTop,    ///< R.Temple, L.Temple, Top.Head (OpenSim gait models).
  kTopFrontRear,  ///< THEA, FHEA, RHEA (Helen Hayes / Motion Analysis).
  /// HeadPoseOptions::head_markers, named by the caller: four markers as the paper's set (left
  /// front, right front, left back, right back), or three (right temple, left temple, and one on
  /// the midline: top, front or chin).
  kCustom,
};

/// What is subtracted to remove overground progression (the paper: a linear fit of C7).
enum class Progression {
  kAuto,        ///< C7 if present; else, if the head moves > 100 mm/s on average, the shoulders
                ///< (RSHO, LSHO) if present or the head centre itself; else nothing (treadmill).
  kNone,        ///< Nothing (treadmill trials).
  kC7,          ///< Linear fit of C7 over time (the paper).
  kShoulders,   ///< Linear fit of the mid-point of RSHO and LSHO.
  kHeadCentre,  ///< Linear fit of the head centre itself.
  kMarker,      ///< Linear fit of HeadPoseOptions::progression_marker (any trunk marker).
};

/// The lab axis that points up.
enum class UpAxis { kAuto, kY, kZ };  ///< kAuto: y for the OpenSim set (kTemplesTop), z otherwise.

struct HeadPoseOptions {
  HeadMarkerSet markers = HeadMarkerSet::kAuto;
  Progression progression = Progression::kAuto;
  UpAxis up = UpAxis::kAuto;
  int sg_window = 17;  ///< The paper's Savitzky-Golay frame length.
  int sg_order = 4;    ///< The paper's Savitzky-Golay order.
  /// Subtract the first frame's head centre, so the trajectory starts at the origin (the rotation
  /// always starts at identity, as in the paper).
  bool zero_start = true;
  /// With markers == kCustom (or non-empty: then used whatever `markers` says): 3 or 4 marker
  /// names in the order of HeadMarkerSet::kCustom.
  std::vector<std::string> head_markers;
  /// With progression == kMarker (or non-empty): the marker whose linear fit is removed.
  std::string progression_marker;
};

/// What computeHeadTrajectory() chose and found.
struct HeadPoseReport {
  HeadMarkerSet markers = HeadMarkerSet::kAuto;
  Progression progression = Progression::kAuto;
  UpAxis up = UpAxis::kAuto;
  Eigen::Vector3d forward_lab = Eigen::Vector3d::UnitX();  ///< Locomotion x in lab coordinates.
  double progression_speed_mm_s = 0.0;  ///< Horizontal speed of the progression fit (or head fit).
  std::size_t gap_samples_filled = 0;   ///< Head-marker samples filled by interpolation.
  /// The marker-defined head frame at the first frame in the locomotion frame (what the start
  /// rotation removal takes out; near identity when the markers sit as the set expects).
  Eigen::Matrix3d start_rotation = Eigen::Matrix3d::Identity();
};

/// Name of each enum value as the CLI spells it ("auto", "four", "temples-top", ...).
std::string toString(HeadMarkerSet set);
std::string toString(Progression progression);

/// The paper's method (section "Robotic System for Simulating Human Head Motion"):
/// centre = mean of the head markers minus the progression fit; orientation from the best-fit plane
/// normal (z) and the back-to-front direction (x), both expressed in the locomotion frame (x along
/// the walking direction, z up, y = z × x); the start rotation removed (R(t)·R(0)ᵀ); Euler ZYX;
/// pose, velocity and acceleration by Savitzky-Golay (order 4, frame 17, 'interp' edges,
/// delta = 1/rate). Gaps in head markers are filled by linear interpolation (held at the ends).
/// @throws petmoco::ConfigError if markers are missing, a marker has no valid sample, or the
/// record is shorter than the SG window.
Trajectory computeHeadTrajectory(const MarkerData& data, const HeadPoseOptions& options = {},
                                 HeadPoseReport* report = nullptr);

/// Euler ZYX angles (roll, pitch, yaw) in radians of R = Rz(yaw)·Ry(pitch)·Rx(roll), pitch in
/// [-pi/2, pi/2].
Eigen::Vector3d eulerZyxFromRotation(const Eigen::Matrix3d& rotation);
/// R = Rz(yaw)·Ry(pitch)·Rx(roll) from (roll, pitch, yaw) in radians.
Eigen::Matrix3d rotationFromEulerZyx(const Eigen::Vector3d& roll_pitch_yaw);

}  // namespace petmoco::motion
