// SPDX-License-Identifier: MIT
// Trajectory CSV writer and reader, and the per-axis mean/SD table.
#include "petmoco/motion/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "petmoco/error.hpp"
#include "text_util.hpp"

namespace petmoco::motion {
namespace {

const std::array<const char*, 19> kColumns = {
    "t",     "x",      "y",    "z",  "roll", "pitch", "yaw",   "vx",     "vy",  "vz",
    "vroll", "vpitch", "vyaw", "ax", "ay",   "az",    "aroll", "apitch", "ayaw"};

/// The largest magnitude a value of each column may have (docs/safety.md, "Load-time
/// validation"): a head motion the UR3 can replay. Positions within the UR3's 500 mm reach,
/// angles within a half turn, speeds and accelerations far beyond a head's (0.35 m/s in the
/// paper) but bounded, so that a finite absurdity (1e308) is refused instead of being replayed
/// as a speedl clamped to the robot's limit. Time within 10^6 s.
constexpr std::array<double, 19> kLimits = {1e6,    500.0,  500.0,  500.0,  180.0,  180.0,  180.0,
                                            5000.0, 5000.0, 5000.0, 1000.0, 1000.0, 1000.0, 1e5,
                                            1e5,    1e5,    1e5,    1e5,    1e5};

}  // namespace

void writeTrajectoryCsv(const std::string& path, const Trajectory& trajectory,
                        const std::vector<std::string>& comments) {
  // Refuse before touching the file: a non-finite value is a defect upstream, never output.
  for (std::size_t i = 0; i < trajectory.samples.size(); ++i) {
    const TrajectorySample& s = trajectory.samples[i];
    bool finite = std::isfinite(s.t);
    for (std::size_t a = 0; a < 6; ++a) {
      finite = finite && std::isfinite(s.pose[a]) && std::isfinite(s.velocity[a]) &&
               std::isfinite(s.acceleration[a]);
    }
    if (!finite) {
      throw ConfigError(path + ": refusing to write a non-finite value (sample " +
                        std::to_string(i + 1) + ")");
    }
  }
  std::ofstream out(path);
  if (!out) {
    throw ConfigError(path + ": cannot open the trajectory file for writing");
  }
  for (const std::string& c : comments) {
    out << "# " << c << '\n';
  }
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    out << (i ? "," : "") << kColumns[i];
  }
  out << '\n';
  char buf[64];
  for (const TrajectorySample& s : trajectory.samples) {
    std::snprintf(buf, sizeof buf, "%.6f", s.t);
    out << buf;
    for (const auto* v : {&s.pose, &s.velocity, &s.acceleration}) {
      for (const double x : *v) {
        std::snprintf(buf, sizeof buf, ",%.6f", x);
        out << buf;
      }
    }
    out << '\n';
  }
  out.close();
  if (!out) {
    throw ConfigError(path + ": writing the trajectory file failed");
  }
}

Trajectory readTrajectoryCsv(const std::string& path) {
  detail::CsvRows rows(path, "trajectory");
  auto fail = [&rows](int line, const std::string& field, const std::string& why) {
    rows.fail(line, field, why);
  };
  std::vector<std::string> header;
  rows.next(header);
  const int header_line = rows.line();
  if (header.empty()) {
    fail(header_line, "header", "no header line");
  }
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) {
    index[detail::trim(header[i])] = i;
  }
  std::array<std::size_t, 19> col{};
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    const auto it = index.find(kColumns[k]);
    if (it == index.end()) {
      fail(header_line, std::string("column ") + kColumns[k], "missing from the header");
    }
    col[k] = it->second;
  }
  Trajectory out;
  std::vector<std::string> f;
  while (rows.next(f)) {
    rows.requireWidth(f, header.size());
    std::array<double, 19> v{};
    for (std::size_t k = 0; k < kColumns.size(); ++k) {
      if (!detail::parseNumber(f[col[k]], v[k]) || std::isnan(v[k])) {
        fail(rows.line(), kColumns[k], "'" + f[col[k]] + "' is not a finite number");
      }
      if (std::abs(v[k]) > kLimits[k]) {
        char limit[32];
        std::snprintf(limit, sizeof limit, "%g", kLimits[k]);
        fail(rows.line(), kColumns[k],
             "'" + f[col[k]] + "' is beyond the trajectory's range +-" + limit);
      }
    }
    TrajectorySample s;
    s.t = v[0];
    for (std::size_t a = 0; a < 6; ++a) {
      s.pose[a] = v[1 + a];
      s.velocity[a] = v[7 + a];
      s.acceleration[a] = v[13 + a];
    }
    if (!out.samples.empty() && s.t <= out.samples.back().t) {
      fail(rows.line(), "t", "does not increase");
    }
    out.samples.push_back(s);
  }
  if (out.samples.size() < 2) {
    fail(rows.line(), "data", "needs at least 2 rows");
  }
  const double span = out.samples.back().t - out.samples.front().t;
  out.rate_hz = detail::snapRate(static_cast<double>(out.samples.size() - 1) / span);
  const double dt = 1.0 / out.rate_hz;
  for (std::size_t i = 1; i < out.samples.size(); ++i) {
    const double step = out.samples[i].t - out.samples[i - 1].t;
    if (std::abs(step - dt) > 0.1 * dt) {
      fail(0, "t",
           "step " + std::to_string(step) + " s before row " + std::to_string(i + 1) +
               " is not the uniform 1/rate = " + std::to_string(dt) + " s");
    }
  }
  return out;
}

TrajectoryStats trajectoryStats(const Trajectory& trajectory, double skip_s) {
  TrajectoryStats st;
  st.skip_s = skip_s;
  if (trajectory.samples.empty()) {
    throw ConfigError("trajectory statistics: the trajectory is empty");
  }
  const double t0 = trajectory.samples.front().t + skip_s;
  std::array<std::array<double, 6>, 3> sum{};
  std::array<std::array<double, 6>, 3> sum2{};
  for (const TrajectorySample& s : trajectory.samples) {
    if (s.t < t0 - 1e-9) {
      continue;
    }
    ++st.samples;
    for (std::size_t a = 0; a < 6; ++a) {
      sum[0][a] += s.pose[a];
      sum[1][a] += s.velocity[a];
      sum[2][a] += s.acceleration[a];
    }
  }
  if (st.samples == 0) {
    throw ConfigError("trajectory statistics: no sample left after skipping " +
                      std::to_string(skip_s) + " s");
  }
  const double n = static_cast<double>(st.samples);
  std::array<std::array<double, 6>, 3> mean{};
  for (std::size_t q = 0; q < 3; ++q) {
    for (std::size_t a = 0; a < 6; ++a) {
      mean[q][a] = sum[q][a] / n;
    }
  }
  // Second pass about the mean (numerically stable).
  for (const TrajectorySample& s : trajectory.samples) {
    if (s.t < t0 - 1e-9) {
      continue;
    }
    for (std::size_t a = 0; a < 6; ++a) {
      const double d0 = s.pose[a] - mean[0][a];
      const double d1 = s.velocity[a] - mean[1][a];
      const double d2 = s.acceleration[a] - mean[2][a];
      sum2[0][a] += d0 * d0;
      sum2[1][a] += d1 * d1;
      sum2[2][a] += d2 * d2;
    }
  }
  for (std::size_t a = 0; a < 6; ++a) {
    st.displacement[a] = {mean[0][a], std::sqrt(sum2[0][a] / n)};
    st.velocity[a] = {mean[1][a], std::sqrt(sum2[1][a] / n)};
    st.acceleration[a] = {mean[2][a], std::sqrt(sum2[2][a] / n)};
  }
  return st;
}

std::string formatStatsTable(const TrajectoryStats& st) {
  std::ostringstream out;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "Mean and SD of displacement, velocity and acceleration (%zu samples, first %.3g s "
                "skipped)\nUnits: mm, mm/s, mm/s^2 (x, y, z); deg, deg/s, deg/s^2 (roll, pitch, "
                "yaw)\n",
                st.samples, st.skip_s);
  out << buf;
  std::snprintf(buf, sizeof buf, "%-6s %10s %10s %10s %10s %10s %10s\n", "axis", "Displ.mean",
                "Displ.SD", "Vel.mean", "Vel.SD", "Acc.mean", "Acc.SD");
  out << buf;
  for (std::size_t a = 0; a < 6; ++a) {
    std::snprintf(buf, sizeof buf, "%-6s %10.3f %10.3f %10.3f %10.3f %10.3f %10.3f\n",
                  kAxisNames[a], st.displacement[a].mean, st.displacement[a].sd,
                  st.velocity[a].mean, st.velocity[a].sd, st.acceleration[a].mean,
                  st.acceleration[a].sd);
    out << buf;
  }
  return out.str();
}

namespace {

double hermite(double x0, double d0, double x1, double d1, double h, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * x0 + (u3 - 2 * u2 + u) * h * d0 + (-2 * u3 + 3 * u2) * x1 +
         (u3 - u2) * h * d1;
}

}  // namespace

Trajectory resampleTrajectory(const Trajectory& in, double rate_hz) {
  if (in.samples.size() < 2 || !(in.rate_hz > 0.0) || !(rate_hz > 0.0)) {
    throw ConfigError("resampleTrajectory: needs two samples and positive rates");
  }
  Trajectory out;
  out.rate_hz = rate_hz;
  const double t0 = in.samples.front().t, t1 = in.samples.back().t;
  const double h = 1.0 / in.rate_hz;
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) * rate_hz + 1e-9)) + 1;
  out.samples.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = t0 + static_cast<double>(k) / rate_hz;
    const double x = (t - t0) * in.rate_hz;
    auto i = static_cast<std::size_t>(std::floor(x));
    if (i + 1 >= in.samples.size()) i = in.samples.size() - 2;
    const double u = std::min(1.0, x - static_cast<double>(i));
    const TrajectorySample& a = in.samples[i];
    const TrajectorySample& b = in.samples[i + 1];
    TrajectorySample s;
    s.t = t - t0;
    for (std::size_t j = 0; j < 6; ++j) {
      s.pose[j] = hermite(a.pose[j], a.velocity[j], b.pose[j], b.velocity[j], h, u);
      s.velocity[j] =
          hermite(a.velocity[j], a.acceleration[j], b.velocity[j], b.acceleration[j], h, u);
      s.acceleration[j] = a.acceleration[j] + u * (b.acceleration[j] - a.acceleration[j]);
    }
    out.samples.push_back(s);
  }
  return out;
}

}  // namespace petmoco::motion
