// SPDX-License-Identifier: MIT
// petmoco-vboard --robots: the strings from two simulated robots' real-time streams (ursim on
// loopback TCP) in the lab's scene. With both robots still at their start, the helmet sits at the
// ring's nominal pose: every string stays at its nominal length, so its lines do not move.
#include "robot_lines.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>

#include "petmoco/cosim/lab.hpp"
#include "petmoco/ursim/server.hpp"

namespace petmoco::test {
namespace {

std::unique_ptr<ursim::UrSimServer> labRobot(ursim::RobotModel model) {
  const cosim::Scene scene;
  const cosim::SceneFrames frames = cosim::solveScene(scene);
  ursim::ServerConfig c;
  c.rt_port = 0;
  c.dashboard_port = 0;
  c.controller.robot = model;
  const bool ur3 = model == ursim::RobotModel::kUr3;
  c.controller.q_initial = ur3 ? scene.ur3_q : scene.ur5_q;
  c.controller.tcp = ur3 ? frames.ur3_tcp : frames.ur5_tcp;
  auto s = std::make_unique<ursim::UrSimServer>(c);
  s->start();
  return s;
}

TEST(VboardRobotLines, StillRobotsInTheLabSceneGiveStillStringsFromTheFirstCycle) {
  auto ur3 = labRobot(ursim::RobotModel::kUr3);
  auto ur5 = labRobot(ursim::RobotModel::kUr5);
  vboard::RobotAddress a3{"127.0.0.1", ur3->rtPort()}, a5{"127.0.0.1", ur5->rtPort()};
  vboard::RobotLines lines(a3, a5, kin::StringPlatform::proposedGeometry(),
                           plant::StringEncoderConfig{});
  // The first 40 ms of board time, queried no faster than wall time (as the virtual board does),
  // so that several packets arrive meanwhile. A knot from a default pose (both TCPs at their
  // bases' origins, as the first knots once were until the next packet) puts the strings hundreds
  // of millimetres away; the next packet then runs them through thousands of counts.
  const std::uint64_t end = 40 * vboard::RobotLines::kKnotCycles;
  const auto t0 = std::chrono::steady_clock::now();
  const plant::Lines first = lines.linesAt(0);
  int changes = 0;
  for (std::uint64_t c = 0; c < end;) {
    const std::uint64_t next = lines.holdUntil(c);
    ASSERT_GT(next, c);
    c = next;
    std::this_thread::sleep_until(t0 + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                           static_cast<double>(c) / 0.049152)));
    if (c < end && lines.linesAt(c) != first) ++changes;
  }
  EXPECT_EQ(changes, 0);
  EXPECT_GE(lines.packets(), 6u);  // 2 x 125 Hz over 40 ms, the first packets included
}

}  // namespace
}  // namespace petmoco::test
