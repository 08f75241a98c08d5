// SPDX-License-Identifier: MIT
// Tests of StringPlatform: the proposed geometry, the config file, IK, Jacobian, counts.
#include "petmoco/kin/string_platform.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/kin/forward_kinematics.hpp"
#include "test_util.hpp"

namespace petmoco::kin {
namespace {

// Table of docs/kinematics.md (proposed geometry) (b_i, p_i to 3 decimals, nominal lengths to 6).
constexpr double kTableB[6][3] = {{157.569, -27.784, 85},   {157.569, 27.784, 85},
                                  {-54.723, 150.351, 85},   {-102.846, 122.567, 85},
                                  {-102.846, -122.567, 85}, {-54.723, -150.351, 85}};
constexpr double kTableP[6][3] = {{86.011, -48.754, 0}, {86.011, 48.754, 0},   {9.151, 84.677, 0},
                                  {-95.162, 35.923, 0}, {-95.162, -35.923, 0}, {9.151, -84.677, 0}};
constexpr double kTableLength[6] = {113.072277, 113.072277, 124.972282,
                                    121.619566, 121.619566, 124.972282};

std::string outputPath(const std::string& file) {
  return std::string(PETMOCO_KIN_TEST_OUTPUT_DIR) + "/" + file;
}

/// A valid geometry text (the proposed one), to be broken line by line in the tests.
std::string goodText() { return StringPlatform::proposedGeometry().toConfigText(); }

/// Replaces the first occurrence of `from` in `text`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

/// The ConfigError message parse() throws for `text`, or "" if it does not throw.
std::string parseError(const std::string& text) {
  try {
    StringPlatform::parse(text, "bad.cfg");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// Line number (1-based) of the first line of `text` that starts with `prefix`.
int lineOf(const std::string& text, const std::string& prefix) {
  int line = 1;
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text.compare(pos, prefix.size(), prefix) == 0) return line;
    pos = text.find('\n', pos);
    if (pos == std::string::npos) break;
    ++pos;
    ++line;
  }
  return -1;
}

/// Text of line `line` (1-based) without its newline.
std::string lineText(const std::string& text, int line) {
  std::istringstream in(text);
  std::string l;
  for (int k = 0; k < line; ++k) std::getline(in, l);
  return l;
}

/// Whitespace-separated field k (0 = "string") of the line of string i.
std::string field(const std::string& text, int i, int k) {
  std::istringstream in(lineText(text, lineOf(text, "string " + std::to_string(i) + " ")));
  std::string f;
  for (int n = 0; n <= k; ++n) in >> f;
  return f;
}

/// `text` with field k of string i's line replaced by `value`.
std::string withField(const std::string& text, int i, int k, const std::string& value) {
  const int line = lineOf(text, "string " + std::to_string(i) + " ");
  std::istringstream in(lineText(text, line));
  std::vector<std::string> f;
  std::string w;
  while (in >> w) f.push_back(w);
  f.at(static_cast<std::size_t>(k)) = value;
  std::string rebuilt;
  for (const std::string& x : f) rebuilt += (rebuilt.empty() ? "" : " ") + x;
  std::string out = text;
  const std::string old = lineText(text, line);
  out.replace(out.find(old), old.size(), rebuilt);
  return out;
}

TEST(ProposedGeometry, MatchesTheReferenceTable) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  const Vector6 l = platform.lengths(Pose::identity());
  for (int i = 0; i < kNumStrings; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(platform.ringPoints()(k, i), kTableB[i][k], 5.1e-4) << i;
      EXPECT_NEAR(platform.helmetPoints()(k, i), kTableP[i][k], 5.1e-4) << i;
    }
    EXPECT_NEAR(l(i), kTableLength[i], 5.1e-7) << i;
    EXPECT_EQ(platform.countsPerMm()(i), 60.0);
  }
}

TEST(ProposedGeometry, ShippedFileEqualsTheCodeAndTheTableLengths) {
  const std::string path = StringPlatform::proposedGeometryPath();
  const StringPlatform file = StringPlatform::load(path);
  const StringPlatform code = StringPlatform::proposedGeometry();
  EXPECT_EQ(file.name(), "proposed_6_6");
  EXPECT_LT((file.ringPoints() - code.ringPoints()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((file.helmetPoints() - code.helmetPoints()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((file.offsets() - code.offsets()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(file.countsPerMm(), code.countsPerMm());
  const Vector6 l = file.lengths(Pose::identity());
  for (int i = 0; i < kNumStrings; ++i) EXPECT_NEAR(l(i), kTableLength[i], 5.1e-7) << i;
  // Offsets are the nominal lengths, so zero counts mean the nominal pose.
  EXPECT_LT((file.lengthsFromCounts(Counts{}) - l).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(ProposedGeometry, ConditionAndLengthRangeOverTheGridMatchTheReference) {
  // Reference 1.2: cond 2.6 at nominal, <= 6.7 over the 3^6 grid of +-20 mm / +-10 deg, lengths
  // 63-180 mm over that grid.
  const StringPlatform platform = StringPlatform::proposedGeometry();
  EXPECT_NEAR(scaledCondition(platform.jacobian(Pose::identity())), 2.6, 0.05);
  double worst = 0.0, shortest = 1e9, longest = 0.0;
  const double steps[3] = {-1.0, 0.0, 1.0};
  for (double x : steps)
    for (double y : steps)
      for (double z : steps)
        for (double r : steps)
          for (double p : steps)
            for (double w : steps) {
              const Pose pose = Pose::fromXyzRpyDeg(20 * x, 20 * y, 20 * z, 10 * r, 10 * p, 10 * w);
              worst = std::max(worst, scaledCondition(platform.jacobian(pose)));
              const Vector6 l = platform.lengths(pose);
              shortest = std::min(shortest, l.minCoeff());
              longest = std::max(longest, l.maxCoeff());
            }
  EXPECT_LE(worst, 6.75);
  EXPECT_GE(worst, 6.0);  // the grid does reach the stated worst case
  EXPECT_NEAR(shortest, 63.0, 1.0);
  EXPECT_NEAR(longest, 180.0, 1.0);
}

// A second formulation of the pose, written here without the library's Pose or Eigen geometry:
// the extrinsic x-y-z rotation as the quaternion product q = qz(yaw) qy(pitch) qx(roll), applied
// to a point as v' = v + 2 w (u x v) + 2 u x (u x v) (u, w: vector and scalar parts).
struct Quat {
  double w, x, y, z;
};
Quat mul(const Quat& a, const Quat& b) {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
void cross(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
/// Length of string i at (x, y, z mm; roll, pitch, yaw deg), from the table's points.
double tableLength(int i, const double xyz[3], double roll_deg, double pitch_deg, double yaw_deg) {
  const double d = 3.14159265358979323846 / 360.0;  // half-angle per degree
  const Quat qx{std::cos(roll_deg * d), std::sin(roll_deg * d), 0, 0};
  const Quat qy{std::cos(pitch_deg * d), 0, std::sin(pitch_deg * d), 0};
  const Quat qz{std::cos(yaw_deg * d), 0, 0, std::sin(yaw_deg * d)};
  const Quat q = mul(qz, mul(qy, qx));
  const double u[3] = {q.x, q.y, q.z};
  double uv[3], uuv[3];
  cross(u, kTableP[i], uv);
  cross(u, uv, uuv);
  double sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double mapped = kTableP[i][k] + 2 * q.w * uv[k] + 2 * uuv[k] + xyz[k];
    sq += (mapped - kTableB[i][k]) * (mapped - kTableB[i][k]);
  }
  return std::sqrt(sq);
}

TEST(StringPlatform, LengthsMatchASecondFormulationFromTheTable) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  const double poses[][6] = {{5, -7, 3, 4, -6, 8},      {0, 0, 0, 0, 0, 0},
                             {-20, 15, -10, 0, 0, 0},   {0, 0, 0, 15, 0, 0},
                             {0, 0, 0, 0, -12, 0},      {0, 0, 0, 0, 0, 20},
                             {12, 9, -14, -9, 11, -17}, {-3, 18, 7, 10, 10, 10}};
  for (const auto& v : poses) {
    const Vector6 l = platform.lengths(Pose::fromXyzRpyDeg(v[0], v[1], v[2], v[3], v[4], v[5]));
    for (int i = 0; i < kNumStrings; ++i) {
      // The table has 3 decimals: points within 0.5 um per coordinate.
      EXPECT_NEAR(l(i), tableLength(i, v, v[3], v[4], v[5]), 2e-3)
          << "string " << i << " at " << v[0] << " " << v[1] << " " << v[2] << " " << v[3] << " "
          << v[4] << " " << v[5];
    }
  }
}

TEST(StringPlatform, JacobianMatchesCentralFiniteDifferences) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  std::mt19937_64 rng(11);
  const double h = 1e-5;  // mm and rad
  for (int trial = 0; trial < 50; ++trial) {
    const Pose pose = test::randomEnvelopePose(rng);
    const Matrix6 j = platform.jacobian(pose);
    Matrix6 fd;
    for (int k = 0; k < 3; ++k) {
      Pose plus = pose, minus = pose;
      plus.translation_mm(k) += h;
      minus.translation_mm(k) -= h;
      fd.col(k) = (platform.lengths(plus) - platform.lengths(minus)) / (2 * h);
      // Rotation columns: angular velocity in the ring frame, R(eps) = exp(eps e_k) R.
      plus = pose;
      minus = pose;
      plus.rotation = expSo3(h * Eigen::Vector3d::Unit(k)) * pose.rotation;
      minus.rotation = expSo3(-h * Eigen::Vector3d::Unit(k)) * pose.rotation;
      fd.col(3 + k) = (platform.lengths(plus) - platform.lengths(minus)) / (2 * h);
    }
    ASSERT_LT((j - fd).cwiseAbs().maxCoeff(), 1e-6) << trial;
  }
}

TEST(StringPlatform, TwistFromStringRatesInvertsStringRates) {
  const StringPlatform platform = StringPlatform::proposedGeometry();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Pose pose = test::randomEnvelopePose(rng);
    Vector6 twist;
    twist << 300 * n(rng), 300 * n(rng), 300 * n(rng), n(rng), n(rng), n(rng);
    const Vector6 rates = platform.stringRates(pose, twist);
    // Rates by differentiating IK along the motion: l(x(t)) with t small.
    const double dt = 1e-6;
    auto moved = [&](double s) {
      Pose p = pose;
      p.translation_mm += s * twist.head<3>();
      p.rotation = expSo3(s * twist.tail<3>()) * pose.rotation;
      return platform.lengths(p);
    };
    ASSERT_LT((rates - (moved(dt) - moved(-dt)) / (2 * dt)).cwiseAbs().maxCoeff(), 1e-4);
    ASSERT_LT((platform.twistFromStringRates(pose, rates) - twist).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(StringPlatform, CountsConvertWithOffsetAndResolution) {
  std::array<StringSpec, kNumStrings> specs{};
  const StringPlatform base = StringPlatform::proposedGeometry();
  for (int i = 0; i < kNumStrings; ++i) {
    specs[i] = base.spec(i);
    specs[i].offset_mm = 100.0 + i;
    specs[i].counts_per_mm = 60.0 + 10 * i;
  }
  const StringPlatform platform(specs);
  const Counts counts = {600, -600, 0, 900, -1, 120000};
  const Vector6 l = platform.lengthsFromCounts(counts);
  EXPECT_DOUBLE_EQ(l(0), 110.0);  // 100 + 600/60
  EXPECT_DOUBLE_EQ(l(1), 101.0 - 600.0 / 70.0);
  EXPECT_DOUBLE_EQ(l(2), 102.0);
  EXPECT_DOUBLE_EQ(l(3), 103.0 + 10.0);  // 900/90
  EXPECT_DOUBLE_EQ(l(4), 104.0 - 0.01);  // -1/100
  EXPECT_DOUBLE_EQ(l(5), 105.0 + 1090.9090909090909);
  const Vector6 back = platform.countsFromLengths(l);
  for (int i = 0; i < kNumStrings; ++i) EXPECT_NEAR(back(i), counts[i], 1e-9);
  Vector6 count_rates;
  count_rates << 60, 70, 80, 90, 100, 110;
  EXPECT_LT((platform.stringRatesFromCountRates(count_rates) - Vector6::Ones()).norm(), 1e-15);
}

TEST(GeometryFile, ConfigTextRoundTripsExactly) {
  const StringPlatform a = StringPlatform::proposedGeometry();
  const std::string path = outputPath("roundtrip_geometry.cfg");
  a.save(path);
  const StringPlatform b = StringPlatform::load(path);
  EXPECT_EQ(b.name(), a.name());
  EXPECT_EQ(b.ringPoints(), a.ringPoints());
  EXPECT_EQ(b.helmetPoints(), a.helmetPoints());
  EXPECT_EQ(b.offsets(), a.offsets());
  EXPECT_EQ(b.countsPerMm(), a.countsPerMm());
}

TEST(GeometryFile, AcceptsCommentsBlankLinesAndAnyStringOrder) {
  std::string text =
      "# comment line\n\nformat = petmoco-string-platform 1   # trailing comment\n"
      "name = test rig\n";
  const StringPlatform base = StringPlatform::proposedGeometry();
  for (int i = kNumStrings - 1; i >= 0; --i) {
    const StringSpec s = base.spec(i);
    text += "  string " + std::to_string(i + 1) + "\t" + std::to_string(s.b_ring_mm.x()) + " " +
            std::to_string(s.b_ring_mm.y()) + " " + std::to_string(s.b_ring_mm.z()) + " " +
            std::to_string(s.p_helmet_mm.x()) + " " + std::to_string(s.p_helmet_mm.y()) + " " +
            std::to_string(s.p_helmet_mm.z()) + " 120 60   # string " + std::to_string(i + 1) +
            "\n";
  }
  const StringPlatform p = StringPlatform::parse(text, "inline");
  EXPECT_EQ(p.name(), "test rig");
  EXPECT_NEAR(p.ringPoints()(1, 3), 122.567111, 1e-6);
  EXPECT_EQ(p.offsets()(0), 120.0);
}

TEST(GeometryFile, MissingFileIsAConfigErrorNamingThePath) {
  try {
    StringPlatform::load(outputPath("does_not_exist.cfg"));
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.cfg"), std::string::npos) << e.what();
  }
}

TEST(GeometryFile, BadFileErrorNamesFileLineAndReason) {
  const std::string path = outputPath("bad_geometry.cfg");
  const std::string broken = withField(goodText(), 1, 9, "0");  // string 1 counts/mm
  {
    std::ofstream out(path);
    out << broken;
  }
  try {
    StringPlatform::load(path);
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    const std::string where = path + ":" + std::to_string(lineOf(broken, "string 1")) + ":";
    EXPECT_NE(msg.find(where), std::string::npos) << msg;
    EXPECT_NE(msg.find("counts_per_mm must be positive"), std::string::npos) << msg;
  }
}

TEST(GeometryFile, RejectsEachKindOfBadContent) {
  const std::string good = goodText();
  struct Case {
    std::string text;
    std::string reason;
    std::string line_prefix;  // the line the message must name ("" if none)
    int line = 0;             // or that line number, if not 0
  };
  const int s3 = lineOf(good, "string 3");
  const std::string s3_line = lineText(good, s3);
  std::string no_string3 = good;
  no_string3.erase(no_string3.find(s3_line), s3_line.size() + 1);
  // String 6 made identical to string 1 (same points, different offset).
  std::string same_as_1 = good;
  for (int k = 2; k <= 7; ++k) same_as_1 = withField(same_as_1, 6, k, field(good, 1, k));
  std::string zero_len = good;
  for (int k = 5; k <= 7; ++k) zero_len = withField(zero_len, 5, k, field(good, 5, k - 3));
  const std::vector<Case> cases = {
      {no_string3, "missing string 3", ""},
      {good + s3_line + "\n", "duplicate string 3 (first defined on line " + std::to_string(s3), "",
       static_cast<int>(std::count(good.begin(), good.end(), '\n')) + 1},
      {withField(good, 2, 2, "nan"), "bx 'nan' is not a finite number", "string 2"},
      {withField(good, 4, 6, "inf"), "py 'inf' is not a finite number", "string 4"},
      {withField(good, 3, 8, "12abc"), "offset_mm '12abc' is not a finite number", "string 3"},
      {withField(good, 3, 4, "1e999"), "bz '1e999' is not a finite number", "string 3"},
      {withField(good, 1, 9, "-60"), "counts_per_mm must be positive", "string 1"},
      {zero_len, "zero length at the nominal pose", "string 5"},
      {same_as_1, "string 6 duplicates string 1", "string 6"},
      {replaced(good, "string 2 ", "string 2 1 "), "found 10", "string 2"},
      {replaced(good, "string 2 ", "string 7 "), "is not one of 1..6", "string 7"},
      {replaced(good, "string 2 ", "string 1.5 "), "is not one of 1..6", "string 1.5"},
      {replaced(good, "format = petmoco-string-platform 1", "format = other 2"),
       "unsupported format", "format"},
      {replaced(good, "format = petmoco-string-platform 1", ""), "missing 'format", ""},
      {replaced(good, "name = ", "colour = "), "unknown key 'colour'", "colour"},
      {replaced(good, "string 1 ", "strong 1 "), "expected 'key = value'", "strong"},
  };
  for (const Case& c : cases) {
    const std::string msg = parseError(c.text);
    ASSERT_FALSE(msg.empty()) << "accepted, expected: " << c.reason;
    EXPECT_NE(msg.find(c.reason), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind("bad.cfg", 0), 0u) << msg;
    if (!c.line_prefix.empty() || c.line != 0) {
      const int line = c.line != 0 ? c.line : lineOf(c.text, c.line_prefix);
      const std::string where = "bad.cfg:" + std::to_string(line) + ":";
      EXPECT_NE(msg.find(where), std::string::npos) << msg << " (wanted " << where << ")";
    }
  }
}

TEST(StringPlatform, ConstructorRejectsInvalidGeometry) {
  std::array<StringSpec, kNumStrings> specs{};
  const StringPlatform base = StringPlatform::proposedGeometry();
  for (int i = 0; i < kNumStrings; ++i) specs[i] = base.spec(i);
  specs[2].counts_per_mm = 0.0;
  EXPECT_THROW(StringPlatform(specs, "x"), ConfigError);
  specs[2].counts_per_mm = 60.0;
  specs[4].p_helmet_mm.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(StringPlatform(specs, "x"), ConfigError);
  specs[4] = base.spec(4);
  EXPECT_NO_THROW(StringPlatform(specs, "x"));
}

}  // namespace
}  // namespace petmoco::kin
