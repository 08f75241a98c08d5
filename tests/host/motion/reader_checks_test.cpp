// SPDX-License-Identifier: MIT
// What the marker readers refuse: gaps in frame numbers or time, non-uniform sampling, counts and
// frame numbers that do not fit an integer, and coordinates no capture volume holds; and the
// trajectory writer's refusal of non-finite values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "c3d_writer.hpp"
#include "petmoco/error.hpp"
#include "petmoco/motion/markers.hpp"
#include "petmoco/motion/trajectory.hpp"

namespace {

using petmoco::ConfigError;
using petmoco::motion::MarkerData;
using petmoco::motion::readC3d;
using petmoco::motion::readMarkerCsv;
using petmoco::motion::readTrc;
using petmoco::test::buildC3d;
using petmoco::test::C3dSpec;
using petmoco::test::Proc;
using petmoco::test::writeFile;

const std::string kOut = PETMOCO_TEST_OUTPUT_DIR;

std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = kOut + "/" + name;
  std::ofstream(path) << text;
  return path;
}

template <typename Fn>
std::string errorOf(Fn fn) {
  try {
    fn();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const char* kTrcHeader =
    "PathFileType\t4\t(X/Y/Z)\tt.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\n"
    "60.00\t60.00\t4\t1\tmm\t60.00\n"
    "Frame#\tTime\tA\t\t\n"
    "\t\tX1\tY1\tZ1\n"
    "\n";

std::string trc(const std::string& rows) { return std::string(kTrcHeader) + rows; }

TEST(TrcChecks, AcceptsTimesRoundedToTheMillisecond) {
  // OpenSim writes 60 Hz times to 3 decimals (0.017, 0.033, 0.050).
  const std::string path =
      writeText("rounded.trc", trc("1\t0.000\t1\t2\t3\n2\t0.017\t1\t2\t3\n3\t0.033\t1\t2\t3\n"
                                   "4\t0.050\t1\t2\t3\n"));
  const MarkerData d = readTrc(path);
  EXPECT_EQ(d.frames, 4u);
}

TEST(TrcChecks, RefusesSkippedFrameNumbers) {
  const std::string path =
      writeText("skipped.trc", trc("1\t0.000\t1\t2\t3\n2\t0.017\t1\t2\t3\n4\t0.050\t1\t2\t3\n"
                                   "5\t0.067\t1\t2\t3\n"));
  const std::string msg = errorOf([&] { readTrc(path); });
  EXPECT_NE(msg.find("frame number jumps from 2 to 4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 9"), std::string::npos) << msg;
}

TEST(TrcChecks, RefusesNonUniformTime) {
  // Consecutive frame numbers, but the third sample comes a whole period late.
  const std::string path =
      writeText("nonuniform.trc", trc("1\t0.000\t1\t2\t3\n2\t0.017\t1\t2\t3\n3\t0.050\t1\t2\t3\n"
                                      "4\t0.067\t1\t2\t3\n"));
  const std::string msg = errorOf([&] { readTrc(path); });
  EXPECT_NE(msg.find("not on the uniform 60 Hz grid"), std::string::npos) << msg;
}

TEST(TrcChecks, RefusesFrameNumbersAndCountsThatAreNotIntegers) {
  const std::string huge =
      writeText("huge_frame.trc", trc("1e30\t0.000\t1\t2\t3\n2\t0.017\t1\t2\t3\n3\t0.033\t1\t2\t3\n"
                                      "4\t0.050\t1\t2\t3\n"));
  EXPECT_NE(errorOf([&] { readTrc(huge); }).find("'1e30' is not a frame number"),
            std::string::npos);
  std::string header(kTrcHeader);
  header.replace(header.find("\t4\t1\t"), 5, "\t4\t1e30\t");
  const std::string markers = writeText("huge_markers.trc", header + "1\t0\t1\t2\t3\n");
  EXPECT_NE(errorOf([&] { readTrc(markers); }).find("NumMarkers"), std::string::npos);
  header = kTrcHeader;
  header.replace(header.find("\t4\t1\t"), 5, "\t1e300\t1\t");
  const std::string frames = writeText("huge_frames.trc", header + "1\t0\t1\t2\t3\n");
  EXPECT_NE(errorOf([&] { readTrc(frames); }).find("NumFrames"), std::string::npos);
}

TEST(TrcChecks, RefusesCoordinatesBeyondAnyCaptureVolume) {
  const std::string path =
      writeText("far.trc", trc("1\t0.000\t1\t2\t3\n2\t0.017\t1e308\t2\t3\n3\t0.033\t1\t2\t3\n"
                               "4\t0.050\t1\t2\t3\n"));
  EXPECT_NE(errorOf([&] { readTrc(path); }).find("beyond"), std::string::npos);
}

TEST(MarkerCsvChecks, RefusesSkippedFrames) {
  const std::string path = writeText("skipped.csv",
                                     "frame,time_s,A_x,A_y,A_z\n"
                                     "1,0.00,1,2,3\n2,0.01,1,2,3\n5,0.04,1,2,3\n6,0.05,1,2,3\n");
  const std::string msg = errorOf([&] { readMarkerCsv(path); });
  EXPECT_NE(msg.find("frame number jumps from 2 to 5 (2 frames missing"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 4"), std::string::npos) << msg;
}

TEST(MarkerCsvChecks, RefusesNonUniformTime) {
  // Frame numbers consecutive, times with one 40 ms hole in a 100 Hz record.
  std::string text = "frame,time_s,A_x,A_y,A_z\n";
  for (int k = 0; k < 20; ++k) {
    const double t = 0.01 * k + (k >= 10 ? 0.03 : 0.0);
    text += std::to_string(k + 1) + "," + std::to_string(t) + ",1,2,3\n";
  }
  const std::string path = writeText("hole.csv", text);
  const std::string msg = errorOf([&] { readMarkerCsv(path); });
  EXPECT_NE(msg.find("not on the uniform"), std::string::npos) << msg;
}

TEST(MarkerCsvChecks, RefusesCoordinatesBeyondAnyCaptureVolumeAndHugeFrameNumbers) {
  const std::string far = writeText("far.csv",
                                    "frame,time_s,A_x,A_y,A_z\n"
                                    "1,0.00,1,2,3\n2,0.01,-1e308,2,3\n3,0.02,1,2,3\n");
  EXPECT_NE(errorOf([&] { readMarkerCsv(far); }).find("beyond"), std::string::npos);
  const std::string frame = writeText("frame.csv",
                                      "frame,time_s,A_x,A_y,A_z\n"
                                      "1e30,0.00,1,2,3\n2,0.01,1,2,3\n3,0.02,1,2,3\n");
  EXPECT_NE(errorOf([&] { readMarkerCsv(frame); }).find("not a frame number"), std::string::npos);
}

C3dSpec tinySpec() {
  C3dSpec s;
  s.labels = {"A"};
  for (int f = 0; f < 4; ++f) s.frames.push_back({{{1.0 * f, 2.0, 3.0, 1.0}}});
  return s;
}

TEST(C3dChecks, RefusesAPointFramesCountBeyondTheFile) {
  const std::pair<double, const char*> cases[] = {
      {1152921504606846976.0 /* 2^60 */, "POINT:FRAMES"},
      {1e30, "POINT:FRAMES"},
      {70000.0, "truncated"}};
  for (const auto& [frames, why] : cases) {
    C3dSpec s = tinySpec();
    s.point_frames_float = frames;
    const std::string path = kOut + "/frames.c3d";
    writeFile(path, buildC3d(s));
    const std::string msg = errorOf([&] { readC3d(path); });
    EXPECT_NE(msg.find(why), std::string::npos) << frames << ": " << msg;
  }
}

TEST(C3dChecks, RefusesCoordinatesBeyondAnyCaptureVolume) {
  C3dSpec s = tinySpec();
  s.frames[2][0][0] = 1e30;
  const std::string path = kOut + "/far.c3d";
  writeFile(path, buildC3d(s));
  EXPECT_NE(errorOf([&] { readC3d(path); }).find("beyond"), std::string::npos);
}

TEST(TrajectoryWriter, RefusesNonFiniteValuesAndLeavesNoFile) {
  petmoco::motion::Trajectory tr;
  tr.rate_hz = 10.0;
  tr.samples.resize(3);
  for (std::size_t i = 0; i < 3; ++i) tr.samples[i].t = 0.1 * static_cast<double>(i);
  tr.samples[1].velocity[2] = std::nan("");
  const std::string path = kOut + "/nan_trajectory.csv";
  std::remove(path.c_str());
  const std::string msg = errorOf([&] { petmoco::motion::writeTrajectoryCsv(path, tr); });
  EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  EXPECT_FALSE(std::ifstream(path).good());
}

TEST(TrajectoryWriter, ReportsAWriteErrorOnAFullDevice) {
  petmoco::motion::Trajectory tr;
  tr.rate_hz = 10.0;
  tr.samples.resize(2000);
  for (std::size_t i = 0; i < tr.samples.size(); ++i)
    tr.samples[i].t = 0.1 * static_cast<double>(i);
  if (!std::ofstream("/dev/full")) GTEST_SKIP() << "no /dev/full";
  EXPECT_NE(errorOf([&] { petmoco::motion::writeTrajectoryCsv("/dev/full", tr); }).find("failed"),
            std::string::npos);
}

}  // namespace
