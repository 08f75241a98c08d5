// SPDX-License-Identifier: MIT
// List-mode motion correction: each line of response moved into the head (helmet) frame with the
// encoder-measured pose at its detection time.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "petmoco/imaging/pet_scanner.hpp"
#include "petmoco/imaging/pose_track.hpp"

namespace petmoco::imaging {

/// Counters of one LorCorrector::correct() call.
struct LorCorrectionStats {
  std::size_t events = 0;
  std::size_t outside_track = 0;  ///< events before/after the track (the end pose was used)
};

/// Settings of LorCorrector.
struct LorCorrectorOptions {
  /// Place each end point uniformly over its crystal's face (tangential and axial pitch) instead
  /// of at its centre: a Monte-Carlo model of the crystal's width, from a hash of the event (no
  /// state; the same event always gets the same points). Centre points make a static point
  /// source too sharp, because the discrete set of centre-to-centre lines aliases on a fine voxel
  /// grid, while a moving head's corrected lines spread over the faces anyway; sampling the
  /// faces gives both the same detector response (docs/imaging.md, "PET reconstruction").
  bool sample_crystal_faces = true;
};

/// Moves LORs from the ring frame into the helmet frame: a_H = T(t)^-1 a_R, b_H likewise, with
/// T(t) the measured pose interpolated at the event time. Set-up precomputes, per track sample,
/// the inverse pose as a float 3x4 and its change to the next sample; per event the 3x4 is
/// blended linearly over the 1 ms interval (the blend leaves orthonormality by (omega dt)^2 / 8,
/// under 1e-6 at 90 deg/s, i.e. < 0.2 um on the 175 mm ring) and applied to both crystal
/// points, computed from small per-ring tables (azimuth, height) that stay in the L1 cache. Events
/// must come in non-decreasing time; the interval is found by a cursor, so the cost per event is
/// constant.
class LorCorrector {
 public:
  /// @throws petmoco::ConfigError when the scanner is invalid or the track is empty.
  LorCorrector(const ScannerGeometry& scanner, const PoseTrack& T_ring_helmet_measured,
               const LorCorrectorOptions& options = {});

  /// Corrects n events into out[0..n). Never allocates or throws. An event whose crystal id is
  /// out of range gets NaN end points.
  LorCorrectionStats correct(const LorEvent* events, std::size_t n, Lor* out) const noexcept;
  /// The same LORs in the ring frame (no correction).
  void uncorrected(const LorEvent* events, std::size_t n, Lor* out) const noexcept;

  const ScannerGeometry& scanner() const noexcept { return scanner_; }

 private:
  /// Ring-frame point of a crystal's face at (u, v) in [-0.5, 0.5) pitches (tangential, axial).
  void endPoint(std::uint32_t crystal, float u, float v, float out[3]) const noexcept;

  ScannerGeometry scanner_;
  LorCorrectorOptions options_;
  float pitch_t_ = 0.0F;  // transaxial pitch (mm)
  float pitch_z_ = 0.0F;  // axial pitch (mm)
  float radius_ = 0.0F;
  std::uint32_t per_ring_ = 0;
  std::uint32_t count_ = 0;
  double inv_per_ring_ = 0.0;
  std::vector<float> cos_, sin_;  // azimuth of crystal k of a ring
  std::vector<float> z_;          // height of each ring
  std::vector<std::int64_t> t_ns_;
  std::vector<float> inverse_;  // 12 floats per sample: rows of [R^T | -R^T t]
  std::vector<float> delta_;    // 12 floats per sample: next minus this (0 for the last)
  std::vector<float> inv_dt_;   // 1 / (t_k+1 - t_k) in 1/ns (0 for the last)
};

}  // namespace petmoco::imaging
