// SPDX-License-Identifier: MIT
// The virtual board's stimulus: trajectory files, sines, and their encoder lines against the
// plant evaluated exactly in every cycle.
#include "stimulus.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include "petmoco/error.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "vboard.hpp"

namespace petmoco::test {
namespace {

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = std::string(PETMOCO_VBOARD_TEST_OUT) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(VboardTrajectory, InterpolatesLinearlyAndHoldsTheEnds) {
  const auto path = writeFile("traj_ok.csv",
                              "t_s,L1,L2,L3,L4,L5,L6,L7,L8\n"
                              "# comment\n"
                              "0.0,100,101,102,103,104,105,106,107\n"
                              "\n"
                              "0.5,110,101,92,103,104,105,106,107\n"
                              "1.5, 110 ,121,92,103,104,105,106,7\n");
  vboard::TrajectoryStimulus s(path);
  EXPECT_EQ(s.rows(), 3u);
  vboard::Lengths l{};
  s.lengthsAt(-1.0, l);
  EXPECT_DOUBLE_EQ(l[0], 100.0);
  s.lengthsAt(0.25, l);  // halfway through the first segment
  EXPECT_DOUBLE_EQ(l[0], 105.0);
  EXPECT_DOUBLE_EQ(l[2], 97.0);
  s.lengthsAt(1.0, l);  // halfway through the second
  EXPECT_DOUBLE_EQ(l[1], 111.0);
  EXPECT_DOUBLE_EQ(l[7], 57.0);
  s.lengthsAt(0.1, l);  // going back in time still works
  EXPECT_DOUBLE_EQ(l[0], 102.0);
  s.lengthsAt(9.0, l);
  EXPECT_DOUBLE_EQ(l[7], 7.0);
}

TEST(VboardTrajectory, RejectsMalformedRowsNamingTheLine) {
  const auto few = writeFile("traj_few.csv", "0,1,2,3,4,5,6,7,8\n1,1,2,3\n");
  try {
    vboard::TrajectoryStimulus s(few);
    FAIL() << "accepted a short row";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  const auto back = writeFile("traj_back.csv", "1,1,2,3,4,5,6,7,8\n1,1,2,3,4,5,6,7,8\n");
  EXPECT_THROW(vboard::TrajectoryStimulus{back}, ConfigError);
  const auto text = writeFile("traj_text.csv", "0,1,2,3,4,5,6,7,8\n1,a,2,3,4,5,6,7,8\n");
  EXPECT_THROW(vboard::TrajectoryStimulus{text}, ConfigError);
  EXPECT_THROW(vboard::TrajectoryStimulus{std::string(PETMOCO_VBOARD_TEST_OUT) + "/none.csv"},
               ConfigError);
}

// Lengths are physical string lengths: negative, absurd (1e300) or beyond the encoders' range are
// refused at load, naming the line and channel (they used to reach an unchecked float cast).
TEST(VboardTrajectory, RejectsLengthsOutsideTheStringRange) {
  const std::pair<const char*, const char*> bad[] = {
      {"-5", "L3 = -5"}, {"1e300", "L3 = "}, {"200.5", "L3 = 200.5"}};
  for (const auto& [value, why] : bad) {
    const auto path = writeFile("traj_range.csv",
                                std::string("0,1,2,3,4,5,6,7,8\n1,1,2,") + value + ",4,5,6,7,8\n");
    try {
      vboard::TrajectoryStimulus s(path);
      FAIL() << "accepted " << value;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(":2: "), std::string::npos) << what;
      EXPECT_NE(what.find(why), std::string::npos) << what;
      EXPECT_NE(what.find("outside the string range 0 .. 200"), std::string::npos) << what;
    }
  }
  // A longer encoder range accepts it.
  const auto path = writeFile("traj_long.csv", "0,1,2,3,4,5,6,7,8\n1,1,2,250,4,5,6,7,8\n");
  EXPECT_EQ(vboard::TrajectoryStimulus(path, 300.0).rows(), 2u);
}

TEST(VboardSine, RejectsASwingOutsideTheStringRange) {
  EXPECT_THROW(vboard::SineStimulus({30}, {1}, 20.0), ConfigError);   // down to -10 mm
  EXPECT_THROW(vboard::SineStimulus({30}, {1}, 190.0), ConfigError);  // up to 220 mm
  EXPECT_NO_THROW(vboard::SineStimulus({30}, {1}, 190.0, 250.0));
}

TEST(VboardSummary, SaturatedCountersAreShownAsLowerBounds) {
  vboard::VboardStats s;
  s.core_counters_valid = true;
  s.core_counters[0] = 0xFFFF;
  s.core_counters[1] = 12;
  s.core_counters[5] = 0xFFFF;
  s.core_counters[6] = 3;
  const std::string line = vboard::coreCounterSummary(s);
  EXPECT_NE(line.find("frames received \u226565535,"), std::string::npos) << line;
  EXPECT_NE(line.find("frames sent 12,"), std::string::npos) << line;
  EXPECT_NE(line.find("dropped \u226565538"), std::string::npos) << line;
  EXPECT_NE(line.find(std::string(vboard::coreCounterName(5)) + " \u226565535"), std::string::npos)
      << line;
  EXPECT_NE(line.find(std::string(vboard::coreCounterName(6)) + " 3"), std::string::npos) << line;
  EXPECT_EQ(vboard::formatSaturating16(65534), "65534");
}

TEST(VboardSine, SpreadsShortListsOverTheChannels) {
  vboard::SineStimulus s({1, 2}, {3}, 50.0);
  EXPECT_DOUBLE_EQ(s.amplitudes()[0], 1.0);
  EXPECT_DOUBLE_EQ(s.amplitudes()[7], 2.0);
  EXPECT_DOUBLE_EQ(s.frequencies()[5], 3.0);
  vboard::Lengths l{};
  s.lengthsAt(1.0 / 12.0, l);  // sin(2 pi 3 / 12) = 1
  EXPECT_NEAR(l[0], 51.0, 1e-12);
  EXPECT_NEAR(l[3], 52.0, 1e-12);
  EXPECT_THROW(vboard::SineStimulus({1, 2, 3, 4, 5, 6, 7, 8, 9}, {1}, 0.0), ConfigError);
  EXPECT_THROW(vboard::SineStimulus({}, {1}, 0.0), ConfigError);
}

TEST(VboardStimulusLines, MatchesThePlantEvaluatedExactlyEveryCycle) {
  // Fast strings (up to 16 mm at 50 Hz: ~300k counts/s, a count every ~160 cycles) so that many
  // edges and index pulses fall inside knot intervals, on knots and after a skipped stretch.
  auto stim = std::make_shared<vboard::SineStimulus>(
      std::vector<double>{2, 4, 6, 8, 10, 12, 14, 16},
      std::vector<double>{50, 40, 30, 20, 50, 40, 30, 50}, 49.3);
  const plant::StringEncoderConfig cfg{};
  vboard::StimulusLines lines(stim, cfg);
  const plant::StringEncoder enc(cfg);
  int edges = 0, mismatches = 0, index_cycles = 0, unexplained = 0;
  std::uint8_t prev_a = 0;
  auto check = [&](std::uint64_t n) {
    const plant::Lines got = lines.linesAt(n);
    vboard::Lengths l{};
    stim->lengthsAt(static_cast<double>(n) / vboard::kSysclkHz, l);
    for (int k = 0; k < vboard::kChannels; ++k) {
      const auto lv = enc.levelsFor(l[static_cast<std::size_t>(k)]);
      const bool ok = ((got.a >> k) & 1) == lv.a && ((got.b >> k) & 1) == lv.b &&
                      ((got.index >> k) & 1) == lv.index;
      if (!ok) {
        // Allowed only where the exact position is within the Hermite bound of a count boundary
        // (stimulus.hpp: 1.2e-7 counts for the fastest string here).
        ++mismatches;
        const double x = l[static_cast<std::size_t>(k)] * cfg.counts_per_mm;
        if (std::fabs(x - std::round(x)) > 1e-5) ++unexplained;
      }
      if (lv.index) ++index_cycles;
    }
    if (got.a != prev_a) ++edges;
    prev_a = got.a;
  };
  for (std::uint64_t n = 0; n < 200000; ++n) check(n);
  for (std::uint64_t n = 3000000; n < 3100000; ++n) check(n);  // after a jump
  EXPECT_EQ(unexplained, 0);
  EXPECT_LE(mismatches, 5);  // a cycle now and then at a boundary, of 2.4 million channel-cycles
  EXPECT_GT(edges, 500);
  EXPECT_GT(index_cycles, 0);
}

TEST(VboardStimulusLines, HoldUntilNeverSkipsAChangeAndTrajectoriesAreExactlyLinear) {
  // A trajectory with sharp corners: between rows the lengths are linear, so every position is
  // floor of the linear interpolation; holdUntil must never jump over a change of the lines.
  const auto path = writeFile("traj_lines.csv",
                              "0.0,120,120,120,120,120,120,120,120\n"
                              "0.002,120.5,119.5,120.25,120,121,119,120,120\n"
                              "0.003,120.1,119.9,120.0,120.6,121,118.2,120,120\n"
                              "0.006,120.1,119.9,120.0,120.6,121,118.2,120,120\n");
  auto stim = std::make_shared<vboard::TrajectoryStimulus>(path);
  vboard::StimulusLines lines(stim, {});
  vboard::StimulusLines stepped(stim, {});
  const plant::StringEncoder enc{};
  std::uint64_t n = 0, jumps = 0;
  int off = 0;
  while (n < 6 * 49152) {
    const plant::Lines l = lines.linesAt(n);
    const std::uint64_t until = lines.holdUntil(n);
    ASSERT_GT(until, n);
    for (std::uint64_t m = n; m < until && m < 6 * 49152; ++m) {
      ASSERT_EQ(stepped.linesAt(m), l) << "cycle " << m << " inside [" << n << ", " << until << ")";
      vboard::Lengths len{};
      stim->lengthsAt(static_cast<double>(m) / vboard::kSysclkHz, len);
      for (int k = 1; k <= 8; ++k) {
        const double x = len[static_cast<std::size_t>(k - 1)] * 60.0;
        if (stepped.position(k) != enc.positionFor(len[static_cast<std::size_t>(k - 1)]) &&
            std::fabs(x - std::round(x)) > 1e-6) {
          ++off;
        }
      }
    }
    if (until > n + 1) ++jumps;
    n = until;
  }
  EXPECT_EQ(off, 0);
  EXPECT_GT(jumps, 100);
  EXPECT_GT(lines.strings().edges(), 100u);
}

}  // namespace
}  // namespace petmoco::test
