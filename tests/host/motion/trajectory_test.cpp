// SPDX-License-Identifier: MIT
// Trajectory files, the statistics table, the shipped trajectory and the petmoco-headmotion tool.
#include "petmoco/motion/trajectory.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/motion/head_pose.hpp"
#include "petmoco/motion/markers.hpp"
#include "petmoco/version.hpp"

namespace {

using petmoco::ConfigError;
using petmoco::motion::readTrajectoryCsv;
using petmoco::motion::Trajectory;
using petmoco::motion::TrajectorySample;
using petmoco::motion::trajectoryStats;
using petmoco::motion::writeTrajectoryCsv;

const std::string kOut = PETMOCO_TEST_OUTPUT_DIR;
const std::string kShared = std::string(PETMOCO_SHARED_DATA_DIR) + "/mocap/";
const std::string kTrc = kShared + "opensim_subject01_walk1_treadmill_60Hz_15s.trc";
const std::string kShipped =
    std::string(PETMOCO_REPO_DIR) + "/data/trajectories/opensim_walk1_treadmill_head.csv";

Trajectory sampleTrajectory() {
  Trajectory tr;
  tr.rate_hz = 10.0;
  for (int i = 0; i < 4; ++i) {
    TrajectorySample s;
    s.t = 0.1 * i;
    for (std::size_t a = 0; a < 6; ++a) {
      s.pose[a] = (i + 1) * (static_cast<double>(a) + 1.0) - 0.123456;
      s.velocity[a] = -2.5 * i + static_cast<double>(a);
      s.acceleration[a] = 1000.0 * (i % 2) - static_cast<double>(a);
    }
    tr.samples.push_back(s);
  }
  return tr;
}

TEST(TrajectoryFile, WriteThenReadRoundTripsToSixDecimals) {
  const Trajectory tr = sampleTrajectory();
  const std::string path = kOut + "/roundtrip.csv";
  writeTrajectoryCsv(path, tr, {"made by a test"});
  {
    std::ifstream in(path);
    std::string first, second;
    std::getline(in, first);
    std::getline(in, second);
    EXPECT_EQ(first, "# made by a test");
    EXPECT_EQ(second,
              "t,x,y,z,roll,pitch,yaw,vx,vy,vz,vroll,vpitch,vyaw,ax,ay,az,aroll,apitch,ayaw");
  }
  const Trajectory back = readTrajectoryCsv(path);
  EXPECT_DOUBLE_EQ(back.rate_hz, 10.0);
  ASSERT_EQ(back.samples.size(), tr.samples.size());
  for (std::size_t i = 0; i < tr.samples.size(); ++i) {
    EXPECT_NEAR(back.samples[i].t, tr.samples[i].t, 5e-7);
    for (std::size_t a = 0; a < 6; ++a) {
      EXPECT_NEAR(back.samples[i].pose[a], tr.samples[i].pose[a], 5e-7);
      EXPECT_NEAR(back.samples[i].velocity[a], tr.samples[i].velocity[a], 5e-7);
      EXPECT_NEAR(back.samples[i].acceleration[a], tr.samples[i].acceleration[a], 5e-7);
    }
  }
}

std::string errorOfReading(const std::string& name, const std::string& text) {
  const std::string path = kOut + "/" + name;
  std::ofstream(path) << text;
  try {
    readTrajectoryCsv(path);
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << name << ": no ConfigError";
  return "";
}

TEST(TrajectoryFile, ReaderRejectsBadFilesNamingLineAndColumn) {
  const std::string header =
      "t,x,y,z,roll,pitch,yaw,vx,vy,vz,vroll,vpitch,vyaw,ax,ay,az,aroll,apitch,ayaw\n";
  const std::string row0 = "0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  const std::string row1 = "0.1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n";
  EXPECT_NE(errorOfReading("no_ayaw.csv", "t,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n")
                .find("column vx: missing"),
            std::string::npos);
  EXPECT_NE(
      errorOfReading("bad_num.csv", header + row0 + "0.1,0,0,abc,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n")
          .find("line 3, z: 'abc' is not a finite number"),
      std::string::npos);
  EXPECT_NE(errorOfReading("short_row.csv", header + row0 + "0.1,0\n").find("2 fields"),
            std::string::npos);
  EXPECT_NE(errorOfReading("decreasing.csv", header + row1 + row0).find("t: does not increase"),
            std::string::npos);
  // Finite but absurd values are refused, not replayed (1e308 mm once ran to exit 0 with the
  // UR3 driven at its speed limit); the range is each column's (docs/safety.md).
  EXPECT_NE(
      errorOfReading("huge_x.csv", header + row0 + "0.1,1e308,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n")
          .find("line 3, x: '1e308' is beyond the trajectory's range +-500"),
      std::string::npos);
  EXPECT_NE(errorOfReading("huge_vyaw.csv",
                           header + row0 + "0.1,0,0,0,0,0,0,0,0,0,0,0,-1001,0,0,0,0,0,0\n")
                .find("line 3, vyaw: '-1001' is beyond the trajectory's range +-1000"),
            std::string::npos);
  EXPECT_NE(errorOfReading("uneven.csv",
                           header + row0 + row1 + "0.35,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n")
                .find("not the uniform"),
            std::string::npos);
}

// Hand computation: pose x = 1, 2, 3, 4 at t = 0, 0.1, 0.2, 0.3; skipping 0.1 s leaves 2, 3, 4:
// mean 3, population SD sqrt(2/3).
TEST(TrajectoryStats, MeanAndPopulationSdAfterSkip) {
  Trajectory tr = sampleTrajectory();
  const auto st = trajectoryStats(tr, 0.1);
  EXPECT_EQ(st.samples, 3u);
  EXPECT_NEAR(st.displacement[0].mean, 3.0 - 0.123456, 1e-12);
  EXPECT_NEAR(st.displacement[0].sd, std::sqrt(2.0 / 3.0), 1e-12);
  // velocity of axis 0: -2.5, -5, -7.5: mean -5, SD 2.5*sqrt(2/3)
  EXPECT_NEAR(st.velocity[0].mean, -5.0, 1e-12);
  EXPECT_NEAR(st.velocity[0].sd, 2.5 * std::sqrt(2.0 / 3.0), 1e-12);
  // acceleration of axis 2: 998, -2, 998: mean 1994/3, SD 1000*sqrt(2)/3
  EXPECT_NEAR(st.acceleration[2].mean, 1994.0 / 3.0, 1e-9);
  EXPECT_NEAR(st.acceleration[2].sd, 1000.0 * std::sqrt(2.0) / 3.0, 1e-9);
  EXPECT_THROW(trajectoryStats(tr, 5.0), ConfigError);
  const std::string table = petmoco::motion::formatStatsTable(st);
  for (const char* axis : {"x ", "y ", "z ", "roll ", "pitch ", "yaw "}) {
    EXPECT_NE(table.find(std::string("\n") + axis), std::string::npos) << table;
  }
}

// A 100 Hz capture replayed at 60 Hz (issue 9: it was replayed as if it were 60 Hz): the
// resampler's cubic Hermite of pose (with the velocity) and of velocity (with the acceleration)
// and its linear acceleration reproduce a cubic motion exactly, at the new rate, from t = 0.
TEST(TrajectoryResample, ACubicMotionAt100HzBecomesTheSameMotionAt60Hz) {
  const auto pose = [](std::size_t a, double t) {
    const double k = static_cast<double>(a) + 1.0;
    return 3.0 * k + 20.0 * k * t - 7.0 * t * t + 4.0 * k * t * t * t;
  };
  const auto vel = [](std::size_t a, double t) {
    const double k = static_cast<double>(a) + 1.0;
    return 20.0 * k - 14.0 * t + 12.0 * k * t * t;
  };
  const auto acc = [](std::size_t a, double t) {
    return -14.0 + 24.0 * (static_cast<double>(a) + 1.0) * t;
  };
  Trajectory in;
  in.rate_hz = 100.0;
  for (int i = 0; i <= 150; ++i) {  // 1.5 s, starting at 2 s (times restart at 0)
    TrajectorySample s;
    s.t = 2.0 + 0.01 * i;
    for (std::size_t a = 0; a < 6; ++a) {
      s.pose[a] = pose(a, 0.01 * i);
      s.velocity[a] = vel(a, 0.01 * i);
      s.acceleration[a] = acc(a, 0.01 * i);
    }
    in.samples.push_back(s);
  }
  const Trajectory out = petmoco::motion::resampleTrajectory(in, 60.0);
  EXPECT_EQ(out.rate_hz, 60.0);
  ASSERT_EQ(out.samples.size(), 91u);  // 0, 1/60, ..., 1.5 s
  for (std::size_t k = 0; k < out.samples.size(); ++k) {
    const TrajectorySample& s = out.samples[k];
    const double t = static_cast<double>(k) / 60.0;
    ASSERT_NEAR(s.t, t, 1e-12);
    for (std::size_t a = 0; a < 6; ++a) {
      EXPECT_NEAR(s.pose[a], pose(a, t), 1e-9) << k << " " << a;
      EXPECT_NEAR(s.velocity[a], vel(a, t), 1e-9) << k << " " << a;
      EXPECT_NEAR(s.acceleration[a], acc(a, t), 1e-9) << k << " " << a;
    }
  }
  Trajectory one = in;
  one.samples.resize(1);
  EXPECT_THROW(petmoco::motion::resampleTrajectory(one, 60.0), ConfigError);
  EXPECT_THROW(petmoco::motion::resampleTrajectory(in, 0.0), ConfigError);
}

// The shipped default input is what the converter makes from the shared TRC today.
TEST(ShippedTrajectory, IsTheCurrentConversionOfTheSharedTreadmillTrial) {
  const Trajectory shipped = readTrajectoryCsv(kShipped);
  EXPECT_DOUBLE_EQ(shipped.rate_hz, 60.0);
  ASSERT_EQ(shipped.samples.size(), 900u);
  if (!std::ifstream(kTrc)) {
    GTEST_SKIP() << "shared data absent: " << kTrc;
  }
  const Trajectory fresh = petmoco::motion::computeHeadTrajectory(petmoco::motion::readTrc(kTrc));
  ASSERT_EQ(fresh.samples.size(), shipped.samples.size());
  for (std::size_t i = 0; i < fresh.samples.size(); ++i) {
    for (std::size_t a = 0; a < 6; ++a) {
      ASSERT_NEAR(shipped.samples[i].pose[a], fresh.samples[i].pose[a], 1e-6) << i;
      ASSERT_NEAR(shipped.samples[i].velocity[a], fresh.samples[i].velocity[a], 1e-6) << i;
      ASSERT_NEAR(shipped.samples[i].acceleration[a], fresh.samples[i].acceleration[a], 1e-6) << i;
    }
  }
}

struct ToolRun {
  int status = -1;
  std::string out;
};

ToolRun runTool(const std::string& args) {
  ToolRun r;
  const std::string cmd = std::string(PETMOCO_HEADMOTION_TOOL) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) {
    return r;
  }
  char buf[4096];
  std::size_t n = 0;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) {
    r.out.append(buf, n);
  }
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

bool haveTool() { return std::string(PETMOCO_HEADMOTION_TOOL).size() > 0; }

// The tool on the shared TRC: exit 0, the CSV has 900 rows, and the printed table equals the
// statistics recomputed here from the written file (first 1 s skipped, as the paper).
TEST(HeadmotionTool, ConvertsSharedTrcAndPrintsTheTable) {
  if (!haveTool()) {
    GTEST_SKIP() << "petmoco-headmotion not built";
  }
  if (!std::ifstream(kTrc)) {
    GTEST_SKIP() << "shared data absent: " << kTrc;
  }
  const std::string out_csv = kOut + "/tool_treadmill.csv";
  std::remove(out_csv.c_str());
  const ToolRun r = runTool(kTrc + " -o " + out_csv);
  ASSERT_EQ(r.status, 0) << r.out;
  const Trajectory tr = readTrajectoryCsv(out_csv);
  ASSERT_EQ(tr.samples.size(), 900u);
  const auto st = trajectoryStats(tr, 1.0);
  EXPECT_EQ(st.samples, 840u);
  std::istringstream lines(r.out);
  std::string line;
  int rows = 0;
  while (std::getline(lines, line)) {
    std::istringstream ls(line);
    std::string axis;
    ls >> axis;
    for (std::size_t a = 0; a < 6; ++a) {
      if (axis != petmoco::motion::kAxisNames[a]) {
        continue;
      }
      double v[6];
      for (double& x : v) {
        ls >> x;
      }
      ASSERT_TRUE(ls) << line;
      ++rows;
      EXPECT_NEAR(v[0], st.displacement[a].mean, 1e-3) << line;
      EXPECT_NEAR(v[1], st.displacement[a].sd, 1e-3) << line;
      EXPECT_NEAR(v[2], st.velocity[a].mean, 1e-3) << line;
      EXPECT_NEAR(v[3], st.velocity[a].sd, 1e-3) << line;
      EXPECT_NEAR(v[4], st.acceleration[a].mean, 1e-3) << line;
      EXPECT_NEAR(v[5], st.acceleration[a].sd, 1e-3) << line;
    }
  }
  EXPECT_EQ(rows, 6) << r.out;
  EXPECT_NE(r.out.find("markers temples-top, progression none"), std::string::npos) << r.out;
}

TEST(HeadmotionTool, ExitCodesForUsageAndRuntimeErrorsAndVersion) {
  if (!haveTool()) {
    GTEST_SKIP() << "petmoco-headmotion not built";
  }
  EXPECT_EQ(runTool("").status, 2);                              // no input, no -o
  EXPECT_EQ(runTool("in.trc -o x.csv --format xyz").status, 2);  // bad option value
  const ToolRun missing = runTool(kOut + "/no_such.trc -o " + kOut + "/x.csv");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("cannot open"), std::string::npos) << missing.out;
  const ToolRun version = runTool("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_NE(version.out.find(petmoco::versionString()), std::string::npos) << version.out;
  EXPECT_EQ(runTool("--help").status, 0);
}

TEST(HeadmotionTool, PlotWritesPng) {
  if (!haveTool()) {
    GTEST_SKIP() << "petmoco-headmotion not built";
  }
  if (!std::ifstream(kTrc)) {
    GTEST_SKIP() << "shared data absent: " << kTrc;
  }
  if (std::system("/usr/bin/python3 -c 'import matplotlib, numpy' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 with matplotlib not available";
  }
  const std::string png = kOut + "/tool_treadmill.png";
  std::remove(png.c_str());
  const ToolRun r = runTool(kTrc + " -o " + kOut + "/tool_plot.csv --plot " + png);
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

std::string fileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream b;
  b << in.rdbuf();
  return b.str();
}

// A copy of the shared TRC in the output folder (so that tests may overwrite or edit it).
std::string copyOfTrc(const std::string& name) {
  const std::string path = kOut + "/" + name;
  std::ofstream(path, std::ios::binary) << fileText(kTrc);
  return path;
}

TEST(HeadmotionTool, RefusesAnOutputThatIsTheInput) {
  if (!haveTool()) {
    GTEST_SKIP() << "petmoco-headmotion not built";
  }
  if (!std::ifstream(kTrc)) {
    GTEST_SKIP() << "shared data absent: " << kTrc;
  }
  const std::string in = copyOfTrc("self.trc");
  const std::string before = fileText(in);
  for (const std::string& out : {in, kOut + "/../output/self.trc"}) {
    const ToolRun r = runTool(in + " -o " + out);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find("is the input"), std::string::npos) << r.out;
    EXPECT_EQ(fileText(in), before) << "the input was changed";
  }
  const ToolRun plot = runTool(in + " -o " + kOut + "/self_out.csv --plot " + in);
  EXPECT_EQ(plot.status, 2) << plot.out;
  EXPECT_EQ(fileText(in), before) << "the input was changed";
}

TEST(HeadmotionTool, OutOfRangeMarkerCoordinateIsAnErrorNotNanOutput) {
  if (!haveTool()) {
    GTEST_SKIP() << "petmoco-headmotion not built";
  }
  if (!std::ifstream(kTrc)) {
    GTEST_SKIP() << "shared data absent: " << kTrc;
  }
  // Replace the first coordinate of data row 10 (frame 10) by 1e308.
  std::string text = fileText(kTrc);
  std::size_t at = text.find("\n10\t");
  ASSERT_NE(at, std::string::npos);
  at = text.find('\t', text.find('\t', at + 1) + 1) + 1;  // after Frame# and Time
  const std::size_t end = text.find('\t', at);
  text.replace(at, end - at, "1e308");
  const std::string in = kOut + "/far_marker.trc";
  std::ofstream(in, std::ios::binary) << text;
  const std::string out = kOut + "/far_marker.csv";
  std::remove(out.c_str());
  const ToolRun r = runTool(in + " -o " + out);
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("beyond"), std::string::npos) << r.out;
  EXPECT_FALSE(std::ifstream(out).good()) << "an output was written";
}

TEST(HeadmotionTool, StdoutWriteErrorExitsOne) {
  if (!haveTool()) {
    GTEST_SKIP() << "petmoco-headmotion not built";
  }
  if (!std::ifstream(kTrc) || !std::ofstream("/dev/full")) {
    GTEST_SKIP() << "shared data or /dev/full absent";
  }
  const std::string cmd = std::string(PETMOCO_HEADMOTION_TOOL) + " " + kTrc + " -o " + kOut +
                          "/full_stdout.csv > /dev/full 2>" + kOut + "/full_stdout.err";
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 1);
  EXPECT_NE(fileText(kOut + "/full_stdout.err").find("writing standard output failed"),
            std::string::npos);
  const std::string cmd_out =
      std::string(PETMOCO_HEADMOTION_TOOL) + " " + kTrc + " -o /dev/full > /dev/null 2>&1";
  const int st_out = std::system(cmd_out.c_str());
  ASSERT_TRUE(WIFEXITED(st_out));
  EXPECT_EQ(WEXITSTATUS(st_out), 1);
}

}  // namespace
