// SPDX-License-Identifier: MIT
// Six-string platform geometry (ring exit points, helmet attachments), config file, IK and
// Jacobian.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "petmoco/kin/pose.hpp"

namespace petmoco::kin {

/// Number of strings (the platform is a 6-6 string/Stewart platform).
inline constexpr int kNumStrings = 6;

/// Encoder counts of the six strings, relative to each string's offset (see StringPlatform).
using Counts = std::array<std::int32_t, kNumStrings>;

/// One string: where it leaves the ring, where it is attached on the helmet, and its encoder.
struct StringSpec {
  Eigen::Vector3d b_ring_mm = Eigen::Vector3d::Zero();    ///< Exit (eyelet) point, ring frame.
  Eigen::Vector3d p_helmet_mm = Eigen::Vector3d::Zero();  ///< Attachment point, helmet frame.
  double offset_mm = 0.0;       ///< String length when the encoder reads 0 counts.
  double counts_per_mm = 60.0;  ///< Encoder resolution (quadrature counts per mm of string).
};

/// Physical limits every geometry must meet when a StringPlatform is built (docs/kinematics.md,
/// "Geometry validation"). The envelope is the grid of poses {-a, 0, +a} in each of x, y, z and
/// roll, pitch, yaw (3^6 poses) about the nominal pose.
struct GeometryLimits {
  /// Coarser than 1 mm per count cannot meet the system's 0.5 mm budget.
  double min_counts_per_mm = 1.0;
  /// 10 nm per count, finer than any string encoder; the 24-bit counter then spans +-84 mm.
  double max_counts_per_mm = 1e5;
  double max_coordinate_mm = 5000.0;      ///< |b|, |p| components and offsets (a ring is < 1 m).
  double min_point_separation_mm = 1.0;   ///< Between two ring exits or two helmet attachments.
  double envelope_translation_mm = 20.0;  ///< Half-width of the working envelope (translation).
  double envelope_rotation_deg = 10.0;    ///< Half-width of the working envelope (each angle).
  /// Largest cond(J scaled) accepted anywhere on the envelope grid (FkOptions::max_condition;
  /// the proposed geometry stays below 6.7).
  double max_condition = 30.0;
  double min_string_length_mm = 1.0;  ///< Shortest string length anywhere on the envelope grid.
  /// Counts relative to the offset must stay within the board's 24-bit counter (+-2^23) over the
  /// envelope.
  double max_abs_counts = 8388607.0;
};

/// The string platform between the PET ring {R} and the helmet {H}.
///
/// Frames (docs/kinematics.md): {R} has z along the ring axis (up), x anterior, y to the subject's
/// left, origin on the ring axis in the nominal helmet attachment plane. {H} coincides with {R} at
/// the nominal pose. `T_ring_helmet` is the helmet pose in the ring frame.
///
/// String i has length l_i = |t + R p_i - b_i| and unit direction u_i = (t + R p_i - b_i) / l_i
/// (from the ring exit point towards the helmet). Counts convert as
/// l_i = offset_i + counts_i / counts_per_mm_i.
///
/// Every member function after construction is allocation-free, lock-free and never throws.
class StringPlatform {
 public:
  /// Validates the geometry against `limits`. @throws petmoco::ConfigError (non-finite value,
  /// counts/mm or a coordinate outside its physical range, a string of zero length at the nominal
  /// pose, coincident strings or attachment points, all points in one plane, and over the working
  /// envelope: an ill-conditioned Jacobian, a string too short or not descending from the ring,
  /// or counts outside the 24-bit counter).
  explicit StringPlatform(const std::array<StringSpec, kNumStrings>& strings,
                          std::string name = "unnamed", const GeometryLimits& limits = {});

  /// Reads a geometry file (format in docs/kinematics.md and data/geometry/proposed_6_6.cfg).
  /// @throws petmoco::ConfigError naming the file, the line and the reason.
  static StringPlatform load(const std::string& path);
  /// Parses geometry text; `source` names it in error messages. @throws petmoco::ConfigError.
  static StringPlatform parse(std::string_view text, const std::string& source);
  /// The config text for this geometry (parse(toConfigText(), ...) reproduces it to 1e-12 mm).
  std::string toConfigText() const;
  /// Writes toConfigText() to `path`. @throws petmoco::ConfigError if the file cannot be written.
  void save(const std::string& path) const;

  /// The proposed 6-6 geometry of docs/kinematics.md built from its
  /// design parameters: ring radius 160 mm at azimuth 120k +- 10 deg, z = 85 mm; helmet ellipse
  /// 105 x 85 mm at parameter angle 60 + 120k +- 25 deg, z = 0; offsets = nominal lengths (counts
  /// read 0 at the nominal pose), 60 counts/mm.
  static StringPlatform proposedGeometry();
  /// Path of the shipped file holding the same geometry (geometry/proposed_6_6.cfg, found by
  /// petmoco::requireDataFile). @throws petmoco::ConfigError if it is nowhere to be found.
  static std::string proposedGeometryPath();

  const std::string& name() const noexcept { return name_; }
  StringSpec spec(int i) const noexcept;
  const Eigen::Matrix<double, 3, kNumStrings>& ringPoints() const noexcept { return b_ring_mm_; }
  const Eigen::Matrix<double, 3, kNumStrings>& helmetPoints() const noexcept {
    return p_helmet_mm_;
  }
  const Vector6& offsets() const noexcept { return offset_mm_; }
  const Vector6& countsPerMm() const noexcept { return counts_per_mm_; }
  /// Shortest and longest length (mm) of each string over the working-envelope grid.
  const Vector6& envelopeMinLengths() const noexcept { return envelope_min_mm_; }
  const Vector6& envelopeMaxLengths() const noexcept { return envelope_max_mm_; }
  /// Largest cond(J scaled) over the working-envelope grid.
  double envelopeMaxCondition() const noexcept { return envelope_max_condition_; }

  /// Inverse kinematics: the six string lengths (mm) at a helmet pose.
  Vector6 lengths(const Pose& T_ring_helmet) const noexcept;
  /// Lengths and the velocity Jacobian J (rows [u_i^T, ((R p_i) x u_i)^T]) in one pass.
  void lengthsAndJacobian(const Pose& T_ring_helmet, Vector6& lengths_mm,
                          Matrix6& jacobian) const noexcept;
  /// Velocity Jacobian: string rates = J * [v; omega], v the velocity (mm/s) of the helmet origin
  /// and omega the angular velocity (rad/s), both in the ring frame.
  Matrix6 jacobian(const Pose& T_ring_helmet) const noexcept;
  /// String rates (mm/s) for a helmet twist [v (mm/s); omega (rad/s)] in the ring frame.
  Vector6 stringRates(const Pose& T_ring_helmet, const Vector6& twist) const noexcept;
  /// Helmet twist [v (mm/s); omega (rad/s)] from string rates (mm/s) by an LU solve of J.
  Vector6 twistFromStringRates(const Pose& T_ring_helmet,
                               const Vector6& string_rates_mm_s) const noexcept;

  /// l_i = offset_i + counts_i / counts_per_mm_i.
  Vector6 lengthsFromCounts(const Counts& counts) const noexcept;
  /// The real-valued counts that would give these lengths (the simulator rounds them).
  Vector6 countsFromLengths(const Vector6& lengths_mm) const noexcept;
  /// String rates (mm/s) from encoder rates (counts/s).
  Vector6 stringRatesFromCountRates(const Vector6& counts_per_s) const noexcept;

 private:
  void checkEnvelope(const GeometryLimits& limits);

  std::string name_;
  Eigen::Matrix<double, 3, kNumStrings> b_ring_mm_;
  Eigen::Matrix<double, 3, kNumStrings> p_helmet_mm_;
  Vector6 offset_mm_;
  Vector6 counts_per_mm_;
  Vector6 envelope_min_mm_;
  Vector6 envelope_max_mm_;
  double envelope_max_condition_ = 0.0;
};

}  // namespace petmoco::kin
