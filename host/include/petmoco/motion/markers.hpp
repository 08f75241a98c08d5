// SPDX-License-Identifier: MIT
// Marker trajectories from motion capture: C3D, TRC and the shared data's marker CSV.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace petmoco::motion {

/// Marker positions of a capture, always in millimetres in the capture system's lab frame.
struct MarkerData {
  std::string source;               ///< File the data came from.
  std::vector<std::string> labels;  ///< Marker names (trailing blanks removed), one per marker.
  double rate_hz = 0.0;             ///< Frame rate.
  int first_frame = 1;              ///< Number of the first frame as the file counts them.
  std::size_t frames = 0;           ///< Number of frames.
  /// Positions, frame-major: xyz[frame * labels.size() + marker] (mm). Gaps hold NaN.
  std::vector<Eigen::Vector3d> xyz;
  /// 1 where the sample is valid; 0 for gaps (C3D residual < 0, empty TRC/CSV fields).
  std::vector<std::uint8_t> valid;

  std::size_t markerCount() const noexcept { return labels.size(); }
  const Eigen::Vector3d& position(std::size_t frame, std::size_t marker) const {
    return xyz[frame * labels.size() + marker];
  }
  bool isValid(std::size_t frame, std::size_t marker) const {
    return valid[frame * labels.size() + marker] != 0;
  }
  /// Index of the first marker with this label, if any.
  std::optional<std::size_t> find(const std::string& label) const;
  /// Time of a frame from the start of the record, frame / rate_hz (s).
  double time(std::size_t frame) const noexcept { return static_cast<double>(frame) / rate_hz; }
};

/// File formats the readers understand.
enum class MarkerFormat { kAuto, kC3d, kTrc, kCsv };

/// Reads a C3D file: processor types Intel (84), DEC (85) and MIPS (86); integer data
/// (POINT:SCALE > 0, scaled by it) and float data (POINT:SCALE < 0, already in units); labels from
/// POINT:LABELS (+ LABELS2...), rate from POINT:RATE; a residual word < 0 marks a gap. Analog data
/// are skipped. POINT:UNITS m/cm/mm are converted to mm.
/// @throws petmoco::ConfigError naming the file, the field and why, for any malformed file.
MarkerData readC3d(const std::string& path);

/// Reads an OpenSim/Motion Analysis TRC file (tab-separated; DataRate, NumFrames, NumMarkers, Units
/// from the header; empty fields are gaps).
/// @throws petmoco::ConfigError naming the file, the line/field and why.
MarkerData readTrc(const std::string& path);

/// Reads the marker CSV of the shared data: header `frame,time_s,<m>_x,<m>_y,<m>_z,...` (mm).
/// The rate is (rows-1)/(t_last-t_first), snapped to the nearest integer Hz when within 0.1 %
/// (the time column is rounded).  Empty or `nan` fields are gaps.
/// @throws petmoco::ConfigError naming the file, the line/field and why.
MarkerData readMarkerCsv(const std::string& path);

/// Reads by `format`, or by the extension (.c3d, .trc, .csv; case-insensitive) for kAuto.
/// @throws petmoco::ConfigError for an unknown extension or a malformed file.
MarkerData readMarkers(const std::string& path, MarkerFormat format = MarkerFormat::kAuto);

}  // namespace petmoco::motion
