// SPDX-License-Identifier: MIT
// URScript command formatting: exact lines, sawUniversalRobot bytes, checks and clamping.
#include "petmoco/ur/command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace {

using petmoco::ur::Command;
using petmoco::ur::CommandLimits;
using petmoco::ur::CommandStyle;
using petmoco::ur::formatCommandString;
using petmoco::ur::FormatOptions;
using petmoco::ur::SpeedL;
using petmoco::ur::StopJ;
using petmoco::ur::StopL;

TEST(UrCommand, SpeedLLineWithFixedDecimals) {
  SpeedL s;
  s.twist = {0.01, -0.005, 0.0, 0.0, 0.0, 0.001};
  s.acceleration = 1.4;
  s.time_s = 0.1;
  EXPECT_EQ(formatCommandString(s),
            "speedl([0.010000,-0.005000,0.000000,0.000000,0.000000,0.001000],1.400000,0.100000)\n");
  FormatOptions three;
  three.decimals = 3;
  EXPECT_EQ(formatCommandString(s, {}, three),
            "speedl([0.010,-0.005,0.000,0.000,0.000,0.001],1.400,0.100)\n");
}

TEST(UrCommand, SawUniversalRobotBytesFromTheReference) {
  // Reference 2.3: speedl([0.0100, -0.0050, 0.0000, 0.0000, 0.0000, 0.0010], 1.4000, 0.1)\n
  SpeedL s;
  s.twist = {0.01, -0.005, 0.0, 0.0, 0.0, 0.001};
  s.acceleration = 1.4;
  s.time_s = 0.1;
  FormatOptions saw;
  saw.style = CommandStyle::kSawUniversalRobot;
  EXPECT_EQ(formatCommandString(s, {}, saw),
            "speedl([0.0100, -0.0050, 0.0000, 0.0000, 0.0000, 0.0010], 1.4000, 0.1)\n");
  EXPECT_EQ(formatCommandString(StopJ{1.4}, {}, saw), "stopj(1.4000)\n");
}

TEST(UrCommand, StopLines) {
  EXPECT_EQ(formatCommandString(StopL{2.5}), "stopl(2.500000)\n");
  EXPECT_EQ(formatCommandString(StopJ{4.0}), "stopj(4.000000)\n");
}

TEST(UrCommand, FixedFormatterMatchesPrintf) {
  // printf is the oracle; values away from rounding ties.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> v(-0.17, 0.17);
  for (int i = 0; i < 2000; ++i) {
    SpeedL s;
    for (double& x : s.twist) x = v(rng);
    s.acceleration = 0.5 + std::fabs(v(rng));
    s.time_s = 0.008;
    char expect[512];
    std::snprintf(expect, sizeof expect, "speedl([%.6f,%.6f,%.6f,%.6f,%.6f,%.6f],%.6f,%.6f)\n",
                  s.twist[0], s.twist[1], s.twist[2], s.twist[3], s.twist[4], s.twist[5],
                  s.acceleration, s.time_s);
    CommandLimits wide;
    wide.max_linear_speed = 10;
    wide.max_angular_speed = 10;
    ASSERT_EQ(formatCommandString(s, wide), expect);
  }
}

TEST(UrCommand, NonFiniteCommandBecomesAStop) {
  CommandLimits lim;
  lim.fallback_stop_deceleration = 3.0;
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    SpeedL s;
    s.twist[2] = bad;
    char buf[256];
    const auto r = petmoco::ur::formatCommand(s, lim, {}, buf, sizeof buf);
    EXPECT_TRUE(r.replaced_by_stop);
    EXPECT_STREQ(buf, "stopl(3.000000)\n");
    SpeedL a;
    a.acceleration = bad;
    EXPECT_EQ(formatCommandString(a, lim), "stopl(3.000000)\n");
  }
  EXPECT_EQ(formatCommandString(StopJ{std::nan("")}, lim), "stopj(3.000000)\n");
}

TEST(UrCommand, ClampsTwistByOneFactorKeepingItsDirection) {
  CommandLimits lim;
  lim.max_linear_speed = 0.1;
  lim.max_angular_speed = 0.5;
  SpeedL s;
  s.twist = {0.3, 0.4, 0.0, 0.0, 0.0, 0.2};  // |v| = 0.5 -> factor 0.2 (|w| 0.2 -> 0.04 ok)
  bool clamped = false, stop = false;
  const Command c = petmoco::ur::limitCommand(s, lim, &clamped, &stop);
  EXPECT_TRUE(clamped);
  EXPECT_FALSE(stop);
  const auto& t = std::get<SpeedL>(c).twist;
  EXPECT_NEAR(t[0], 0.06, 1e-15);
  EXPECT_NEAR(t[1], 0.08, 1e-15);
  EXPECT_NEAR(t[5], 0.04, 1e-15);
  // Angular bound binding: |w| = 2 -> factor 0.25.
  s.twist = {0.02, 0.0, 0.0, 0.0, 2.0, 0.0};
  // Keep the command alive: a reference into the temporary would dangle (use after scope).
  const Command c2 = petmoco::ur::limitCommand(s, lim, &clamped, &stop);
  const auto& t2 = std::get<SpeedL>(c2).twist;
  EXPECT_NEAR(t2[0], 0.005, 1e-15);
  EXPECT_NEAR(t2[4], 0.5, 1e-15);
}

TEST(UrCommand, SpeedClampsStartJustAboveTheirLimits) {
  CommandLimits lim;
  lim.max_linear_speed = 0.1;
  lim.max_angular_speed = 0.5;
  bool clamped = true, stop = true;
  SpeedL s;
  s.acceleration = 0.5;
  s.twist = {0.1, 0.0, 0.0, 0.0, 0.0, 0.5};  // both exactly at their limit: unchanged
  auto t = std::get<SpeedL>(petmoco::ur::limitCommand(s, lim, &clamped, &stop)).twist;
  EXPECT_FALSE(clamped);
  EXPECT_EQ(t[0], 0.1);
  EXPECT_EQ(t[5], 0.5);
  s.twist = {0.0, 0.0, 0.0, 0.0, 0.0, 0.75};  // 1.5 x the angular limit: factor 2/3
  t = std::get<SpeedL>(petmoco::ur::limitCommand(s, lim, &clamped, &stop)).twist;
  EXPECT_TRUE(clamped);
  EXPECT_NEAR(t[5], 0.5, 1e-15);
  s.twist = {0.0, 0.12, 0.0, 0.0, 0.0, 0.0};  // 1.2 x the linear limit
  t = std::get<SpeedL>(petmoco::ur::limitCommand(s, lim, &clamped, &stop)).twist;
  EXPECT_TRUE(clamped);
  EXPECT_NEAR(t[1], 0.1, 1e-15);
}

TEST(UrCommand, ClampsAccelerationTimeAndDeceleration) {
  CommandLimits lim;
  lim.max_linear_acceleration = 2.0;
  lim.max_angular_acceleration = 1.0;
  lim.max_time_s = 0.5;
  lim.max_stop_deceleration = 4.0;
  SpeedL s;
  s.twist = {0.01, 0, 0, 0, 0, 0};
  s.acceleration = 9.0;
  s.time_s = 3.0;
  // a -> 2, and since aRot would default to a = 2 > 1, aRot = 1 is sent explicitly.
  EXPECT_EQ(formatCommandString(s, lim),
            "speedl([0.010000,0.000000,0.000000,0.000000,0.000000,0.000000],2.000000,0.500000,"
            "aRot=1.000000)\n");
  EXPECT_EQ(formatCommandString(StopL{100.0}, lim), "stopl(4.000000)\n");
  EXPECT_EQ(formatCommandString(StopL{-1.0}, lim), "stopl(2.000000)\n");
  s.time_s = -1.0;
  s.acceleration = 0.5;
  EXPECT_EQ(formatCommandString(s, lim),
            "speedl([0.010000,0.000000,0.000000,0.000000,0.000000,0.000000],0.500000,0.000000)\n");
}

TEST(UrCommand, ReportsNoRoom) {
  char buf[16];
  const auto r = petmoco::ur::formatCommand(SpeedL{}, {}, {}, buf, sizeof buf);
  EXPECT_EQ(r.length, 0u);
  EXPECT_STREQ(buf, "");
}

}  // namespace
