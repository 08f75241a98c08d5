// SPDX-License-Identifier: MIT
// List-mode MLEM with Siddon ray tracing on the fly, and the motion-averaged sensitivity.
#include "petmoco/imaging/mlem.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::imaging {
namespace {

struct Segment {
  std::uint32_t index;
  float length_mm;
};

/// Writes the voxels LOR a -> b crosses, with the length (mm) inside each, to `out` (room for
/// nx + ny + nz + 3 entries) and returns their number; 0 when the LOR misses the grid.
std::size_t traceLor(const VoxelGrid& g, const Eigen::Vector3d& lo, const Lor& lor, Segment* out) {
  const Eigen::Vector3d a(lor.a[0], lor.a[1], lor.a[2]);
  const Eigen::Vector3d b(lor.b[0], lor.b[1], lor.b[2]);
  const Eigen::Vector3d d = b - a;
  const double length = d.norm();
  // Finite endpoints far apart can still overflow the difference (1e308 - -1e308).
  if (!(length > 0.0) || !std::isfinite(length) || !a.allFinite() || !b.allFinite()) return 0;
  const int n[3] = {g.nx, g.ny, g.nz};
  const std::ptrdiff_t stride[3] = {1, g.nx, static_cast<std::ptrdiff_t>(g.nx) * g.ny};
  const double v = g.voxel_mm;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double hi = lo(k) + n[k] * v;
    if (std::abs(d(k)) < 1e-12) {
      if (a(k) < lo(k) || a(k) >= hi) return 0;
      continue;
    }
    double ta = (lo(k) - a(k)) / d(k);
    double tb = (hi - a(k)) / d(k);
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (!(t1 > t0)) return 0;
  // Start in the voxel holding the entry point (nudged inside against rounding).
  const double tm = t0 + 1e-9 * (t1 - t0);
  int idx[3];
  int step[3];
  double t_max[3];
  double t_delta[3];
  std::ptrdiff_t linear = 0;
  for (int k = 0; k < 3; ++k) {
    const double p = (a(k) + tm * d(k) - lo(k)) / v;
    // Clamped as a double: the cast of a value beyond int's range is undefined.
    idx[k] = static_cast<int>(std::clamp(std::floor(p), 0.0, static_cast<double>(n[k] - 1)));
    linear += idx[k] * stride[k];
    if (d(k) > 0.0) {
      step[k] = 1;
      t_max[k] = (lo(k) + (idx[k] + 1) * v - a(k)) / d(k);
      t_delta[k] = v / d(k);
    } else if (d(k) < 0.0) {
      step[k] = -1;
      t_max[k] = (lo(k) + idx[k] * v - a(k)) / d(k);
      t_delta[k] = -v / d(k);
    } else {
      step[k] = 0;
      t_max[k] = 1e300;
      t_delta[k] = 1e300;
    }
  }
  std::size_t count = 0;
  double t = t0;
  while (t < t1) {
    int k = t_max[1] < t_max[0] ? 1 : 0;
    if (t_max[2] < t_max[k]) k = 2;
    const double t_next = std::min(t_max[k], t1);
    if (t_next > t) {
      out[count++] =
          Segment{static_cast<std::uint32_t>(linear), static_cast<float>((t_next - t) * length)};
    }
    t = t_next;
    idx[k] += step[k];
    linear += step[k] * stride[k];
    t_max[k] += t_delta[k];
    if (idx[k] < 0 || idx[k] >= n[k]) break;
  }
  return count;
}

}  // namespace

void VoxelGrid::validate() const {
  if (nx <= 0 || ny <= 0 || nz <= 0) {
    throw ConfigError("voxel grid: sizes must be > 0, got " + std::to_string(nx) + " x " +
                      std::to_string(ny) + " x " + std::to_string(nz));
  }
  if (static_cast<double>(nx) * ny * nz > 268435456.0) {
    throw ConfigError("voxel grid: more than 2^28 voxels");
  }
  if (!std::isfinite(voxel_mm) || !(voxel_mm > 0.0)) {
    throw ConfigError("voxel grid: voxel_mm must be finite and > 0");
  }
  if (!center_mm.allFinite()) throw ConfigError("voxel grid: centre must be finite");
}

Eigen::Vector3d VoxelGrid::lowerCorner() const noexcept {
  return center_mm - 0.5 * voxel_mm * Eigen::Vector3d(nx, ny, nz);
}

Eigen::Vector3d VoxelGrid::voxelCenter(int i, int j, int k) const noexcept {
  return lowerCorner() + voxel_mm * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
}

Volume reconstructMlem(const std::vector<Lor>& lors, const VoxelGrid& grid,
                       const MlemOptions& options, const Volume* sensitivity, MlemStats* stats) {
  grid.validate();
  const std::size_t n = grid.size();
  if (sensitivity != nullptr && sensitivity->values.size() != n) {
    throw ConfigError("MLEM: the sensitivity image has another size than the grid");
  }
  const Eigen::Vector3d lo = grid.lowerCorner();
  // Keep the LORs that cross the grid (tracing them once finds out).
  std::vector<std::size_t> used;
  used.reserve(lors.size());
  std::vector<Segment> segments(static_cast<std::size_t>(grid.nx + grid.ny + grid.nz + 3));
  MlemStats st;
  for (std::size_t i = 0; i < lors.size(); ++i) {
    const std::size_t count = traceLor(grid, lo, lors[i], segments.data());
    if (count > 0) {
      used.push_back(i);
      st.voxel_visits += count;
    }
  }
  st.lors_used = used.size();
  st.lors_outside = lors.size() - used.size();

  Volume image{grid, std::vector<float>(n, 1.0F)};
  std::vector<float> back(n);  // float halves the memory traffic of the scatter
  for (int it = 0; it < options.iterations; ++it) {
    std::fill(back.begin(), back.end(), 0.0F);
    for (const std::size_t i : used) {
      const std::size_t count = traceLor(grid, lo, lors[i], segments.data());
      double fp = 0.0;
      for (std::size_t k = 0; k < count; ++k) {
        fp += static_cast<double>(segments[k].length_mm) * image.values[segments[k].index];
      }
      if (!(fp > 0.0)) continue;
      const auto w = static_cast<float>(1.0 / fp);
      for (std::size_t k = 0; k < count; ++k) back[segments[k].index] += segments[k].length_mm * w;
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double s = sensitivity != nullptr ? static_cast<double>(sensitivity->values[j]) : 1.0;
      image.values[j] =
          s > 0.0 ? static_cast<float>(image.values[j] * static_cast<double>(back[j]) / s) : 0.0F;
    }
  }
  if (stats != nullptr) *stats = st;
  return image;
}

Volume sensitivityImage(const VoxelGrid& grid, const ScannerGeometry& scanner,
                        const std::vector<kin::Pose>& T_ring_image) {
  grid.validate();
  scanner.validate();
  if (T_ring_image.empty()) throw ConfigError("sensitivityImage: no poses");
  Volume s{grid, std::vector<float>(grid.size(), 0.0F)};
  for (int k = 0; k < grid.nz; ++k) {
    for (int j = 0; j < grid.ny; ++j) {
      for (int i = 0; i < grid.nx; ++i) {
        const Eigen::Vector3d p = grid.voxelCenter(i, j, k);
        double acc = 0.0;
        for (const kin::Pose& T : T_ring_image)
          acc += scanner.onAxisAcceptance(T.transformPoint(p).z());
        s.values[grid.index(i, j, k)] =
            static_cast<float>(acc / static_cast<double>(T_ring_image.size()));
      }
    }
  }
  return s;
}

}  // namespace petmoco::imaging
