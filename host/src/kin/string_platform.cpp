// SPDX-License-Identifier: MIT
// StringPlatform: geometry validation, the geometry config file, inverse kinematics and Jacobian.
#include "petmoco/kin/string_platform.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

#include "petmoco/data_files.hpp"
#include "petmoco/error.hpp"
#include "petmoco/kin/forward_kinematics.hpp"

namespace petmoco::kin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr char kFormatTag[] = "petmoco-string-platform 1";
/// A string shorter than this at the nominal pose is treated as zero length (its direction, and
/// so its Jacobian row, is undefined).
constexpr double kMinNominalLengthMm = 1e-3;

std::string number(double v) {
  std::ostringstream out;
  out << std::setprecision(6) << v;
  return out.str();
}

/// Empty if the string is usable, else the reason it is not.
std::string checkString(const StringSpec& s, const GeometryLimits& limits) {
  if (!s.b_ring_mm.allFinite()) return "ring point is not finite";
  if (!s.p_helmet_mm.allFinite()) return "helmet point is not finite";
  if (!std::isfinite(s.offset_mm)) return "offset_mm is not finite";
  if (!std::isfinite(s.counts_per_mm)) return "counts_per_mm is not finite";
  if (!(s.counts_per_mm > 0.0)) return "counts_per_mm must be positive";
  if (!(s.counts_per_mm >= limits.min_counts_per_mm &&
        s.counts_per_mm <= limits.max_counts_per_mm)) {
    return "counts_per_mm " + number(s.counts_per_mm) + " is outside the physical range " +
           number(limits.min_counts_per_mm) + " .. " + number(limits.max_counts_per_mm);
  }
  const double max_coord =
      std::max(s.b_ring_mm.cwiseAbs().maxCoeff(), s.p_helmet_mm.cwiseAbs().maxCoeff());
  if (!(max_coord <= limits.max_coordinate_mm)) {
    return "a coordinate of " + number(max_coord) + " mm is beyond the physical range +-" +
           number(limits.max_coordinate_mm) + " mm";
  }
  if (!(s.offset_mm >= 0.0 && s.offset_mm <= limits.max_coordinate_mm)) {
    return "offset_mm " + number(s.offset_mm) + " is outside the physical range 0 .. " +
           number(limits.max_coordinate_mm) + " mm";
  }
  if ((s.p_helmet_mm - s.b_ring_mm).norm() < kMinNominalLengthMm) {
    return "zero length at the nominal pose (ring and helmet points coincide)";
  }
  return {};
}

/// Empty if the two sets of attachment points are usable together, else the reason.
std::string checkPoints(const std::array<StringSpec, kNumStrings>& strings,
                        const GeometryLimits& limits) {
  for (int i = 0; i < kNumStrings; ++i) {
    for (int j = 0; j < i; ++j) {
      const auto si = static_cast<std::size_t>(i);
      const auto sj = static_cast<std::size_t>(j);
      if ((strings[si].b_ring_mm - strings[sj].b_ring_mm).norm() < limits.min_point_separation_mm) {
        return "ring exit points of strings " + std::to_string(j + 1) + " and " +
               std::to_string(i + 1) + " coincide (closer than " +
               number(limits.min_point_separation_mm) + " mm)";
      }
      if ((strings[si].p_helmet_mm - strings[sj].p_helmet_mm).norm() <
          limits.min_point_separation_mm) {
        return "helmet attachment points of strings " + std::to_string(j + 1) + " and " +
               std::to_string(i + 1) + " coincide (closer than " +
               number(limits.min_point_separation_mm) + " mm)";
      }
    }
  }
  // All twelve points in one plane: the strings cannot hold the helmet out of that plane.
  Eigen::Matrix<double, 3, 2 * kNumStrings> points;
  for (int i = 0; i < kNumStrings; ++i) {
    points.col(i) = strings[static_cast<std::size_t>(i)].b_ring_mm;
    points.col(kNumStrings + i) = strings[static_cast<std::size_t>(i)].p_helmet_mm;
  }
  const Eigen::Vector3d centre = points.rowwise().mean();
  const Eigen::Matrix<double, 3, 2 * kNumStrings> centred = points.colwise() - centre;
  const Eigen::JacobiSVD<Eigen::Matrix<double, 3, 2 * kNumStrings>> svd(centred);
  const Eigen::Vector3d& sv = svd.singularValues();
  if (!(sv(2) > 1e-6 * sv(0))) {
    return "all ring and helmet points lie in one plane (the strings cannot hold the helmet out "
           "of it)";
  }
  return {};
}

bool sameString(const StringSpec& a, const StringSpec& b) {
  return (a.b_ring_mm - b.b_ring_mm).norm() < kMinNominalLengthMm &&
         (a.p_helmet_mm - b.p_helmet_mm).norm() < kMinNominalLengthMm;
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return std::string(s.substr(first, last - first + 1));
}

/// Splits on blanks.
std::vector<std::string> fields(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string word;
  while (in >> word) out.push_back(word);
  return out;
}

/// Strict number parse: the whole token must be a finite decimal number.
bool parseFinite(const std::string& token, double& value) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && errno != ERANGE && std::isfinite(value);
}

[[noreturn]] void fail(const std::string& source, int line, const std::string& reason) {
  std::ostringstream msg;
  msg << source;
  if (line > 0) msg << ":" << line;
  msg << ": " << reason;
  throw ConfigError(msg.str());
}

}  // namespace

StringPlatform::StringPlatform(const std::array<StringSpec, kNumStrings>& strings, std::string name,
                               const GeometryLimits& limits)
    : name_(std::move(name)) {
  const auto fail_geometry = [this](const std::string& reason) {
    throw ConfigError("geometry '" + name_ + "': " + reason);
  };
  for (int i = 0; i < kNumStrings; ++i) {
    const std::string reason = checkString(strings[i], limits);
    if (!reason.empty()) {
      throw ConfigError("geometry '" + name_ + "': string " + std::to_string(i + 1) + ": " +
                        reason);
    }
    for (int j = 0; j < i; ++j) {
      if (sameString(strings[i], strings[j])) {
        throw ConfigError("geometry '" + name_ + "': string " + std::to_string(i + 1) +
                          " duplicates string " + std::to_string(j + 1));
      }
    }
    b_ring_mm_.col(i) = strings[i].b_ring_mm;
    p_helmet_mm_.col(i) = strings[i].p_helmet_mm;
    offset_mm_(i) = strings[i].offset_mm;
    counts_per_mm_(i) = strings[i].counts_per_mm;
  }
  if (const std::string reason = checkPoints(strings, limits); !reason.empty()) {
    fail_geometry(reason);
  }
  checkEnvelope(limits);
}

void StringPlatform::checkEnvelope(const GeometryLimits& limits) {
  // Every pose of the 3^6 grid: lengths, direction of each string, counts and conditioning.
  const std::array<double, 3> steps = {-1.0, 0.0, 1.0};
  const double a = limits.envelope_translation_mm;
  const double r = limits.envelope_rotation_deg;
  const double lowest_exit_z = b_ring_mm_.row(2).minCoeff();
  envelope_min_mm_.setConstant(std::numeric_limits<double>::infinity());
  envelope_max_mm_.setConstant(0.0);
  envelope_max_condition_ = 0.0;
  Vector6 pose_values;
  for (int k = 0; k < 729; ++k) {
    int code = k;
    for (int d = 0; d < 6; ++d) {
      const double scale = d < 3 ? a : r;
      pose_values(d) = steps[static_cast<std::size_t>(code % 3)] * scale;
      code /= 3;
    }
    const Pose pose = Pose::fromXyzRpyDeg(pose_values);
    Vector6 l;
    Matrix6 j;
    lengthsAndJacobian(pose, l, j);
    const auto where = [&] {
      std::ostringstream out;
      out << "at the envelope pose (" << pose_values(0) << ", " << pose_values(1) << ", "
          << pose_values(2) << " mm, " << pose_values(3) << ", " << pose_values(4) << ", "
          << pose_values(5) << " deg)";
      return out.str();
    };
    for (int i = 0; i < kNumStrings; ++i) {
      if (!(l(i) >= limits.min_string_length_mm)) {
        throw ConfigError("geometry '" + name_ + "': string " + std::to_string(i + 1) + " is " +
                          number(l(i)) + " mm long " + where() + " (minimum " +
                          number(limits.min_string_length_mm) + " mm)");
      }
      if (!(j(i, 2) < 0.0)) {
        throw ConfigError("geometry '" + name_ + "': string " + std::to_string(i + 1) +
                          " does not descend from its ring exit to the helmet " + where() +
                          " (forward kinematics would reject every solution there)");
      }
      const double counts = std::fabs((l(i) - offset_mm_(i)) * counts_per_mm_(i));
      if (!(counts <= limits.max_abs_counts)) {
        throw ConfigError("geometry '" + name_ + "': string " + std::to_string(i + 1) + " reads " +
                          number(counts) + " counts " + where() +
                          ", beyond the 24-bit counter (offset_mm or counts_per_mm wrong)");
      }
      envelope_min_mm_(i) = std::min(envelope_min_mm_(i), l(i));
      envelope_max_mm_(i) = std::max(envelope_max_mm_(i), l(i));
    }
    if (!(pose.translation_mm.z() < lowest_exit_z)) {
      throw ConfigError("geometry '" + name_ + "': the helmet origin is not below the ring exits " +
                        where());
    }
    const double condition = scaledCondition(j);
    if (!(condition <= limits.max_condition)) {
      throw ConfigError("geometry '" + name_ + "': the Jacobian is ill-conditioned " + where() +
                        " (cond " + number(condition) + ", limit " + number(limits.max_condition) +
                        ")");
    }
    envelope_max_condition_ = std::max(envelope_max_condition_, condition);
  }
}

StringPlatform StringPlatform::parse(std::string_view text, const std::string& source) {
  std::array<StringSpec, kNumStrings> strings{};
  std::array<int, kNumStrings> defined_on_line{};
  std::string name = source;
  bool have_format = false;
  int line_no = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    std::string_view raw = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (const auto hash = raw.find('#'); hash != std::string_view::npos) raw = raw.substr(0, hash);
    const std::string line = trim(raw);
    if (line.empty()) continue;

    if (const auto eq = line.find('='); eq != std::string::npos) {
      const std::string key = trim(std::string_view(line).substr(0, eq));
      const std::string value = trim(std::string_view(line).substr(eq + 1));
      if (key == "format") {
        if (value != kFormatTag) {
          fail(source, line_no,
               "unsupported format '" + value + "' (expected '" + kFormatTag + "')");
        }
        have_format = true;
      } else if (key == "name") {
        if (value.empty()) fail(source, line_no, "empty name");
        name = value;
      } else {
        fail(source, line_no, "unknown key '" + key + "'");
      }
      continue;
    }

    const std::vector<std::string> f = fields(line);
    if (f[0] != "string") fail(source, line_no, "expected 'key = value' or 'string i ...'");
    if (f.size() != 10) {
      fail(source, line_no,
           "a string line has 9 fields after 'string' (i bx by bz px py pz offset_mm "
           "counts_per_mm), found " +
               std::to_string(f.size() - 1));
    }
    double index_value = 0.0;
    if (!parseFinite(f[1], index_value) || index_value != std::floor(index_value) ||
        index_value < 1 || index_value > kNumStrings) {
      fail(source, line_no, "string index '" + f[1] + "' is not one of 1..6");
    }
    const int i = static_cast<int>(index_value) - 1;
    if (defined_on_line[i] != 0) {
      fail(source, line_no,
           "duplicate string " + f[1] + " (first defined on line " +
               std::to_string(defined_on_line[i]) + ")");
    }
    static constexpr const char* kFieldNames[] = {"bx", "by", "bz",        "px",
                                                  "py", "pz", "offset_mm", "counts_per_mm"};
    std::array<double, 8> v{};
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (!parseFinite(f[k + 2], v[k])) {
        fail(source, line_no,
             std::string("string ") + f[1] + ": " + kFieldNames[k] + " '" + f[k + 2] +
                 "' is not a finite number");
      }
    }
    StringSpec s;
    s.b_ring_mm = Eigen::Vector3d(v[0], v[1], v[2]);
    s.p_helmet_mm = Eigen::Vector3d(v[3], v[4], v[5]);
    s.offset_mm = v[6];
    s.counts_per_mm = v[7];
    if (const std::string reason = checkString(s, GeometryLimits{}); !reason.empty()) {
      fail(source, line_no, "string " + f[1] + ": " + reason);
    }
    strings[i] = s;
    defined_on_line[i] = line_no;
  }
  if (!have_format) fail(source, 0, std::string("missing 'format = ") + kFormatTag + "' line");
  for (int i = 0; i < kNumStrings; ++i) {
    if (defined_on_line[i] == 0) fail(source, 0, "missing string " + std::to_string(i + 1));
  }
  for (int i = 0; i < kNumStrings; ++i) {
    for (int j = 0; j < i; ++j) {
      if (sameString(strings[i], strings[j])) {
        fail(source, defined_on_line[i],
             "string " + std::to_string(i + 1) + " duplicates string " + std::to_string(j + 1) +
                 " (line " + std::to_string(defined_on_line[j]) + ")");
      }
    }
  }
  if (const std::string reason = checkPoints(strings, GeometryLimits{}); !reason.empty()) {
    fail(source, 0, reason);
  }
  try {
    return StringPlatform(strings, name);
  } catch (const ConfigError& e) {
    fail(source, 0, e.what());
  }
}

StringPlatform StringPlatform::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, 0, "cannot open geometry file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), path);
}

std::string StringPlatform::toConfigText() const {
  std::ostringstream out;
  out << "# petmoco string-platform geometry (format described in docs/kinematics.md).\n"
      << "# Ring frame {R}: z up along the ring axis, x anterior, y left; helmet frame {H}\n"
      << "# coincides with {R} at the nominal pose. Lengths in mm; l = offset_mm + counts /\n"
      << "# counts_per_mm.\n"
      << "format = " << kFormatTag << "\n"
      << "name = " << name_ << "\n"
      << "# string i  bx by bz (ring)  px py pz (helmet)  offset_mm  counts_per_mm\n";
  out << std::setprecision(17);
  for (int i = 0; i < kNumStrings; ++i) {
    out << "string " << (i + 1);
    for (int k = 0; k < 3; ++k) out << ' ' << b_ring_mm_(k, i);
    for (int k = 0; k < 3; ++k) out << ' ' << p_helmet_mm_(k, i);
    out << ' ' << offset_mm_(i) << ' ' << counts_per_mm_(i) << "\n";
  }
  return out.str();
}

void StringPlatform::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw ConfigError(path + ": cannot open for writing");
  out << toConfigText();
  out.close();
  if (!out) throw ConfigError(path + ": write failed");
}

StringPlatform StringPlatform::proposedGeometry() {
  constexpr double kRingRadiusMm = 160.0;
  constexpr double kRingZMm = 85.0;
  constexpr double kEllipseXMm = 105.0;
  constexpr double kEllipseYMm = 85.0;
  // Table of docs/kinematics.md (proposed geometry): base azimuths and helmet ellipse parameter
  // angles (deg).
  constexpr std::array<double, kNumStrings> kBaseAzimuthDeg = {350, 10, 110, 130, 230, 250};
  constexpr std::array<double, kNumStrings> kHelmetAngleDeg = {325, 35, 85, 155, 205, 275};
  constexpr double kCountsPerMm = 60.0;
  std::array<StringSpec, kNumStrings> strings{};
  for (int i = 0; i < kNumStrings; ++i) {
    const double az = kBaseAzimuthDeg[i] * kPi / 180.0;
    const double th = kHelmetAngleDeg[i] * kPi / 180.0;
    StringSpec& s = strings[i];
    s.b_ring_mm =
        Eigen::Vector3d(kRingRadiusMm * std::cos(az), kRingRadiusMm * std::sin(az), kRingZMm);
    s.p_helmet_mm = Eigen::Vector3d(kEllipseXMm * std::cos(th), kEllipseYMm * std::sin(th), 0.0);
    s.offset_mm = (s.p_helmet_mm - s.b_ring_mm).norm();
    s.counts_per_mm = kCountsPerMm;
  }
  return StringPlatform(strings, "proposed_6_6");
}

std::string StringPlatform::proposedGeometryPath() {
  return requireDataFile("geometry/proposed_6_6.cfg");
}

StringSpec StringPlatform::spec(int i) const noexcept {
  StringSpec s;
  s.b_ring_mm = b_ring_mm_.col(i);
  s.p_helmet_mm = p_helmet_mm_.col(i);
  s.offset_mm = offset_mm_(i);
  s.counts_per_mm = counts_per_mm_(i);
  return s;
}

Vector6 StringPlatform::lengths(const Pose& T_ring_helmet) const noexcept {
  Vector6 l;
  for (int i = 0; i < kNumStrings; ++i) {
    l(i) = (T_ring_helmet.translation_mm + T_ring_helmet.rotation * p_helmet_mm_.col(i) -
            b_ring_mm_.col(i))
               .norm();
  }
  return l;
}

void StringPlatform::lengthsAndJacobian(const Pose& T_ring_helmet, Vector6& lengths_mm,
                                        Matrix6& jacobian) const noexcept {
  for (int i = 0; i < kNumStrings; ++i) {
    const Eigen::Vector3d rp = T_ring_helmet.rotation * p_helmet_mm_.col(i);
    const Eigen::Vector3d d = T_ring_helmet.translation_mm + rp - b_ring_mm_.col(i);
    const double l = d.norm();
    const Eigen::Vector3d u = d / l;
    lengths_mm(i) = l;
    jacobian.block<1, 3>(i, 0) = u.transpose();
    jacobian.block<1, 3>(i, 3) = rp.cross(u).transpose();
  }
}

Matrix6 StringPlatform::jacobian(const Pose& T_ring_helmet) const noexcept {
  Vector6 l;
  Matrix6 j;
  lengthsAndJacobian(T_ring_helmet, l, j);
  return j;
}

Vector6 StringPlatform::stringRates(const Pose& T_ring_helmet,
                                    const Vector6& twist) const noexcept {
  return jacobian(T_ring_helmet) * twist;
}

Vector6 StringPlatform::twistFromStringRates(const Pose& T_ring_helmet,
                                             const Vector6& string_rates_mm_s) const noexcept {
  const Eigen::PartialPivLU<Matrix6> lu(jacobian(T_ring_helmet));
  return lu.solve(string_rates_mm_s);
}

Vector6 StringPlatform::lengthsFromCounts(const Counts& counts) const noexcept {
  Vector6 l;
  for (int i = 0; i < kNumStrings; ++i) {
    l(i) = offset_mm_(i) + static_cast<double>(counts[i]) / counts_per_mm_(i);
  }
  return l;
}

Vector6 StringPlatform::countsFromLengths(const Vector6& lengths_mm) const noexcept {
  return (lengths_mm - offset_mm_).cwiseProduct(counts_per_mm_);
}

Vector6 StringPlatform::stringRatesFromCountRates(const Vector6& counts_per_s) const noexcept {
  return counts_per_s.cwiseQuotient(counts_per_mm_);
}

}  // namespace petmoco::kin
