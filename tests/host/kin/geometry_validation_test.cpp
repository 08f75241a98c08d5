// SPDX-License-Identifier: MIT
// Geometry validation at load time: physical ranges, coincident and coplanar points, and the
// working envelope (conditioning, string direction and length, the 24-bit counter).
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "petmoco/error.hpp"
#include "petmoco/kin/string_platform.hpp"

namespace petmoco::kin {
namespace {

using Specs = std::array<StringSpec, kNumStrings>;

Specs proposedSpecs() {
  const StringPlatform base = StringPlatform::proposedGeometry();
  Specs specs{};
  for (int i = 0; i < kNumStrings; ++i) specs[static_cast<std::size_t>(i)] = base.spec(i);
  return specs;
}

/// The ConfigError message of building `specs`, or "" if accepted.
std::string buildError(const Specs& specs) {
  try {
    StringPlatform platform(specs, "test");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

/// The ConfigError message of parsing the config text of `specs`, or "" if accepted. The text is
/// written by hand so that geometries the constructor rejects can still be put in a file.
std::string fileError(const Specs& specs) {
  std::string text = "format = petmoco-string-platform 1\n";
  char line[512];
  for (int i = 0; i < kNumStrings; ++i) {
    const StringSpec& s = specs[static_cast<std::size_t>(i)];
    std::snprintf(line, sizeof line, "string %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                  i + 1, s.b_ring_mm.x(), s.b_ring_mm.y(), s.b_ring_mm.z(), s.p_helmet_mm.x(),
                  s.p_helmet_mm.y(), s.p_helmet_mm.z(), s.offset_mm, s.counts_per_mm);
    text += line;
  }
  try {
    StringPlatform::parse(text, "geometry.cfg");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expectRejected(const Specs& specs, const std::string& reason) {
  const std::string built = buildError(specs);
  EXPECT_NE(built.find(reason), std::string::npos) << "constructor: '" << built << "'";
  const std::string parsed = fileError(specs);
  EXPECT_NE(parsed.find(reason), std::string::npos) << "file: '" << parsed << "'";
  EXPECT_EQ(parsed.rfind("geometry.cfg", 0), 0u) << parsed;
}

TEST(GeometryValidation, ProposedGeometryPasses) {
  EXPECT_EQ(buildError(proposedSpecs()), "");
  EXPECT_EQ(fileError(proposedSpecs()), "");
}

TEST(GeometryValidation, RejectsCountsPerMmOutsidePhysicalRange) {
  for (const double cpm : {1e300, 1e-300, 0.5, 2e5}) {
    Specs specs = proposedSpecs();
    specs[3].counts_per_mm = cpm;
    expectRejected(specs, "counts_per_mm");
    expectRejected(specs, "physical range");
  }
  for (const double cpm : {1.0, 1000.0, 50000.0}) {
    Specs specs = proposedSpecs();
    for (auto& s : specs) s.counts_per_mm = cpm;
    EXPECT_EQ(buildError(specs), "") << cpm;
  }
}

TEST(GeometryValidation, RejectsCoordinatesAndOffsetsOutsidePhysicalRange) {
  Specs far = proposedSpecs();
  far[1].b_ring_mm.x() = 1e300;
  expectRejected(far, "physical range");
  Specs negative = proposedSpecs();
  negative[2].offset_mm = -5.0;
  expectRejected(negative, "offset_mm -5 is outside the physical range");
  Specs huge_offset = proposedSpecs();
  huge_offset[2].offset_mm = 1e12;
  expectRejected(huge_offset, "offset_mm");
}

TEST(GeometryValidation, RejectsCoincidentAttachmentPoints) {
  Specs helmet = proposedSpecs();
  helmet[1].p_helmet_mm = helmet[0].p_helmet_mm + Eigen::Vector3d(0.2, 0.0, 0.0);
  expectRejected(helmet, "helmet attachment points of strings 1 and 2 coincide");
  Specs ring = proposedSpecs();
  ring[4].b_ring_mm = ring[3].b_ring_mm;
  expectRejected(ring, "ring exit points of strings 4 and 5 coincide");
}

TEST(GeometryValidation, RejectsCoplanarPoints) {
  Specs flat = proposedSpecs();
  for (auto& s : flat) {
    s.b_ring_mm.z() = 0.0;
    s.offset_mm = (s.b_ring_mm - s.p_helmet_mm).norm();
  }
  expectRejected(flat, "lie in one plane");
}

TEST(GeometryValidation, RejectsIllConditionedJacobianOverTheEnvelope) {
  // Every string vertical: nothing holds the helmet sideways (J has no x, y stiffness).
  Specs vertical = proposedSpecs();
  for (auto& s : vertical) {
    s.b_ring_mm = s.p_helmet_mm + Eigen::Vector3d(0.0, 0.0, 85.0);
    s.offset_mm = 85.0;
  }
  expectRejected(vertical, "ill-conditioned");
  // A tighter condition limit than the proposed geometry's envelope maximum (6.7) rejects it,
  // naming the pose.
  GeometryLimits tight;
  tight.max_condition = 3.0;
  const Specs specs = proposedSpecs();
  try {
    StringPlatform p(specs, "tight", tight);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("at the envelope pose"), std::string::npos) << e.what();
  }
  const StringPlatform proposed = StringPlatform::proposedGeometry();
  EXPECT_NEAR(proposed.envelopeMaxCondition(), 6.7, 0.05);  // the reference's "<= 6.7"
  // The reference's length range over the grid: 63-180 mm.
  EXPECT_NEAR(proposed.envelopeMinLengths().minCoeff(), 63.0, 1.0);
  EXPECT_NEAR(proposed.envelopeMaxLengths().maxCoeff(), 180.0, 1.0);
}

TEST(GeometryValidation, RejectsStringsThatDoNotDescendFromTheRing) {
  Specs upside_down = proposedSpecs();
  for (auto& s : upside_down) s.b_ring_mm.z() = -85.0;
  expectRejected(upside_down, "does not descend");
}

TEST(GeometryValidation, RejectsCountsBeyondTheBoardCounter) {
  // 50000 counts/mm with a zero offset reads 6e6 counts per 120 mm string at nominal and more
  // than 2^23 at the long end of the envelope.
  Specs specs = proposedSpecs();
  for (auto& s : specs) {
    s.counts_per_mm = 50000.0;
    s.offset_mm = 0.0;
  }
  expectRejected(specs, "beyond the 24-bit counter");
}

}  // namespace
}  // namespace petmoco::kin
