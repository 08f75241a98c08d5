// SPDX-License-Identifier: MIT
// Head trajectory files (t, pose, velocity, acceleration) and their per-axis statistics.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace petmoco::motion {

/// Axis order of every 6-vector here: x, y, z (mm), roll, pitch, yaw (deg), with the rotation
/// R = Rz(yaw)·Ry(pitch)·Rx(roll) (Euler ZYX).
inline constexpr std::array<const char*, 6> kAxisNames = {"x", "y", "z", "roll", "pitch", "yaw"};

/// One sample: time (s), pose (mm, deg), its first (mm/s, deg/s) and second (mm/s², deg/s²)
/// derivatives.
struct TrajectorySample {
  double t = 0.0;
  std::array<double, 6> pose{};
  std::array<double, 6> velocity{};
  std::array<double, 6> acceleration{};
};

/// A uniformly sampled head trajectory.
struct Trajectory {
  double rate_hz = 0.0;
  std::vector<TrajectorySample> samples;
};

/// Writes the trajectory CSV (see docs/headmotion.md): optional `# ` comment lines, then the
/// header `t,x,y,z,roll,pitch,yaw,vx,vy,vz,vroll,vpitch,vyaw,ax,ay,az,aroll,apitch,ayaw` and one
/// row per sample.
/// @throws petmoco::ConfigError if the file cannot be written.
void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                        const std::vector<std::string>& comments = {});

/// Reads a trajectory CSV: '#' lines are skipped, columns are found by name (all 19 required),
/// t must increase uniformly (rate = (rows-1)/(t_last-t_first), snapped to an integer Hz within
/// 0.1 %; any step more than 10 % off 1/rate is an error).
/// @throws petmoco::ConfigError naming the file, the line, the column and why.
Trajectory readTrajectoryCsv(const std::string& path);

/// The trajectory at another rate: samples every 1/rate_hz from the first to the last time, pose
/// and velocity by cubic Hermite between the original samples (with their velocity and
/// acceleration as the derivatives), acceleration linearly. Times restart at 0.
/// @throws petmoco::ConfigError if the trajectory has fewer than two samples or a rate is not
/// positive.
Trajectory resampleTrajectory(const Trajectory& trajectory, double rate_hz);

/// Mean and standard deviation (population, ddof = 0 as numpy's std).
struct AxisStats {
  double mean = 0.0;
  double sd = 0.0;
};

/// Per-axis statistics of displacement, velocity and acceleration (the paper's table 1).
struct TrajectoryStats {
  std::array<AxisStats, 6> displacement{};
  std::array<AxisStats, 6> velocity{};
  std::array<AxisStats, 6> acceleration{};
  std::size_t samples = 0;  ///< Samples used (after skipping).
  double skip_s = 0.0;      ///< Seconds skipped at the start.
};

/// Statistics over the samples with t >= t_0 + skip_s (the paper leaves out the first 1 s).
/// @throws petmoco::ConfigError if no sample is left.
TrajectoryStats trajectoryStats(const Trajectory& trajectory, double skip_s = 0.0);

/// The table as text, one row per axis: Displ. mean/SD, Vel. mean/SD, Acc. mean/SD.
std::string formatStatsTable(const TrajectoryStats& stats);

}  // namespace petmoco::motion
