// SPDX-License-Identifier: MIT
// Event-by-event LOR motion correction.
#include "petmoco/imaging/lor_correction.hpp"

#include <cmath>
#include <limits>

#include "petmoco/error.hpp"

namespace petmoco::imaging {
namespace {

/// splitmix64: a well-mixed 64-bit hash of a 64-bit input.
inline std::uint64_t mix(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// The k-th 16-bit field of h as a uniform in [-0.5, 0.5).
inline float uniform16(std::uint64_t h, int k) noexcept {
  constexpr float kScale = 1.0F / 65536.0F;
  return (static_cast<float>((h >> (16 * k)) & 0xFFFFU) + 0.5F) * kScale - 0.5F;
}

}  // namespace

LorCorrector::LorCorrector(const ScannerGeometry& scanner, const PoseTrack& track,
                           const LorCorrectorOptions& options)
    : scanner_(scanner), options_(options) {
  scanner_.validate();
  if (track.empty()) throw ConfigError("LorCorrector: the pose track is empty");
  pitch_t_ = static_cast<float>(scanner_.transaxialPitchMm());
  pitch_z_ = static_cast<float>(scanner_.axial_pitch_mm);
  per_ring_ = static_cast<std::uint32_t>(scanner_.crystals_per_ring);
  inv_per_ring_ = 1.0 / scanner_.crystals_per_ring;
  count_ = scanner_.crystalCount();
  // Small tables (they stay in L1): azimuth cos/sin per crystal of a ring, height per ring.
  cos_.resize(per_ring_);
  sin_.resize(per_ring_);
  for (std::uint32_t k = 0; k < per_ring_; ++k) {
    const Eigen::Vector3d c = scanner_.crystalCenter(k);
    cos_[k] = static_cast<float>(c.x() / scanner_.radius_mm);
    sin_[k] = static_cast<float>(c.y() / scanner_.radius_mm);
  }
  z_.resize(static_cast<std::size_t>(scanner_.rings));
  for (int r = 0; r < scanner_.rings; ++r) {
    z_[static_cast<std::size_t>(r)] =
        static_cast<float>(scanner_.crystalCenter(static_cast<std::uint32_t>(r) * per_ring_).z());
  }
  radius_ = static_cast<float>(scanner_.radius_mm);

  const std::size_t m = track.size();
  t_ns_ = track.times();
  inverse_.resize(12 * m);
  delta_.assign(12 * m, 0.0F);
  inv_dt_.assign(m, 0.0F);
  for (std::size_t s = 0; s < m; ++s) {
    const kin::Pose inv = track.poses()[s].inverse();
    float* row = &inverse_[12 * s];
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) row[4 * r + c] = static_cast<float>(inv.rotation(r, c));
      row[4 * r + 3] = static_cast<float>(inv.translation_mm(r));
    }
  }
  for (std::size_t s = 0; s + 1 < m; ++s) {
    for (int k = 0; k < 12; ++k) {
      delta_[12 * s + k] = inverse_[12 * (s + 1) + k] - inverse_[12 * s + k];
    }
    inv_dt_[s] = static_cast<float>(1.0 / static_cast<double>(t_ns_[s + 1] - t_ns_[s]));
  }
}

inline void LorCorrector::endPoint(std::uint32_t crystal, float u, float v,
                                   float out[3]) const noexcept {
  // id = ring * per_ring + k; the double product is exact enough for any id < 2^31.
  const auto ring = static_cast<std::uint32_t>(static_cast<double>(crystal) * inv_per_ring_);
  const std::uint32_t k = crystal - ring * per_ring_;
  const float c = cos_[k], s = sin_[k];
  const float t = u * pitch_t_;  // along the tangent (-s, c)
  out[0] = radius_ * c - t * s;
  out[1] = radius_ * s + t * c;
  out[2] = z_[ring] + v * pitch_z_;
}

LorCorrectionStats LorCorrector::correct(const LorEvent* events, std::size_t n,
                                         Lor* out) const noexcept {
  LorCorrectionStats stats;
  stats.events = n;
  const std::size_t last = t_ns_.size() - 1;
  const bool faces = options_.sample_crystal_faces;
  std::size_t k = 0;
  for (std::size_t e = 0; e < n; ++e) {
    const LorEvent& ev = events[e];
    Lor& lor = out[e];
    while (k < last && t_ns_[k + 1] <= ev.t_ns) ++k;
    float s = 0.0F;
    if (ev.t_ns < t_ns_.front() || (k == last && ev.t_ns > t_ns_[last])) {
      ++stats.outside_track;
    } else if (k < last) {
      s = static_cast<float>(ev.t_ns - t_ns_[k]) * inv_dt_[k];
    }
    if (ev.crystal_a >= count_ || ev.crystal_b >= count_) {
      for (int i = 0; i < 3; ++i) lor.a[i] = lor.b[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    float a[3], b[3];
    if (faces) {
      const std::uint64_t h = mix(static_cast<std::uint64_t>(ev.t_ns) ^
                                  (static_cast<std::uint64_t>(ev.crystal_a) << 21) ^
                                  (static_cast<std::uint64_t>(ev.crystal_b) << 42));
      endPoint(ev.crystal_a, uniform16(h, 0), uniform16(h, 1), a);
      endPoint(ev.crystal_b, uniform16(h, 2), uniform16(h, 3), b);
    } else {
      endPoint(ev.crystal_a, 0.0F, 0.0F, a);
      endPoint(ev.crystal_b, 0.0F, 0.0F, b);
    }
    const float* m0 = &inverse_[12 * k];
    const float* dm = &delta_[12 * k];
    float m[12];
    for (int i = 0; i < 12; ++i) m[i] = m0[i] + s * dm[i];
    for (std::size_t r = 0; r < 3; ++r) {
      lor.a[r] = m[4 * r] * a[0] + m[4 * r + 1] * a[1] + m[4 * r + 2] * a[2] + m[4 * r + 3];
      lor.b[r] = m[4 * r] * b[0] + m[4 * r + 1] * b[1] + m[4 * r + 2] * b[2] + m[4 * r + 3];
    }
  }
  return stats;
}

void LorCorrector::uncorrected(const LorEvent* events, std::size_t n, Lor* out) const noexcept {
  const bool faces = options_.sample_crystal_faces;
  for (std::size_t e = 0; e < n; ++e) {
    const LorEvent& ev = events[e];
    Lor& lor = out[e];
    if (ev.crystal_a >= count_ || ev.crystal_b >= count_) {
      for (int i = 0; i < 3; ++i) lor.a[i] = lor.b[i] = std::numeric_limits<float>::quiet_NaN();
      continue;
    }
    if (faces) {
      const std::uint64_t h = mix(static_cast<std::uint64_t>(ev.t_ns) ^
                                  (static_cast<std::uint64_t>(ev.crystal_a) << 21) ^
                                  (static_cast<std::uint64_t>(ev.crystal_b) << 42));
      endPoint(ev.crystal_a, uniform16(h, 0), uniform16(h, 1), lor.a);
      endPoint(ev.crystal_b, uniform16(h, 2), uniform16(h, 3), lor.b);
    } else {
      endPoint(ev.crystal_a, 0.0F, 0.0F, lor.a);
      endPoint(ev.crystal_b, 0.0F, 0.0F, lor.b);
    }
  }
}

}  // namespace petmoco::imaging
