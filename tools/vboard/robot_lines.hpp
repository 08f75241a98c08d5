// SPDX-License-Identifier: MIT
// The virtual board's strings from two robots' real-time streams (the virtual lab, closed): the
// UR3 carries the helmet and the UR5 the ring, in the lab's scene; each string's length is the IK
// of the relative pose with the same geometry the host uses.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "petmoco/cosim/lab.hpp"
#include "petmoco/kin/string_platform.hpp"
#include "petmoco/plant/lines.hpp"
#include "petmoco/plant/string_lines.hpp"
#include "petmoco/ur/rt_client.hpp"

namespace petmoco::vboard {

/// An address as HOST[:PORT] (default port 30003).
struct RobotAddress {
  std::string host;
  std::uint16_t port = 30003;
};
/// Parses "UR3_HOST[:PORT],UR5_HOST[:PORT]". @throws ConfigError.
void parseRobots(const std::string& text, RobotAddress& ur3, RobotAddress& ur5);

/// Lines of the six strings between the two robots' TCPs (UR3 = helmet, UR5 = ring; channels 7
/// and 8 still). The board's time is wall time since the first query (the virtual board paces to
/// it); knots every kKnotCycles, each from the newest packet of each robot extrapolated with its
/// reported speed to the knot's wall time (at most 50 ms), cubic Hermite between knots.
class RobotLines final : public plant::LineSource {
 public:
  static constexpr std::uint64_t kKnotCycles = 49152;  // 1 ms

  /// Connects to both streams and waits for their first packets.
  /// @throws NetworkError, TimeoutError (no packet within 2 s).
  RobotLines(const RobotAddress& ur3, const RobotAddress& ur5, const kin::StringPlatform& platform,
             const plant::StringEncoderConfig& encoder);

  plant::Lines linesAt(std::uint64_t cycle) override { return lines_.linesAt(cycle); }
  std::uint64_t holdUntil(std::uint64_t cycle) override { return lines_.holdUntil(cycle); }
  std::uint64_t packets() const noexcept;

 private:
  struct Stream {
    std::unique_ptr<ur::RtClient> client;
    std::chrono::steady_clock::time_point received;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    kin::Vector6 twist = kin::Vector6::Zero();
    void drain();
    /// The TCP pose and twist extrapolated to `at` (at most 50 ms past the packet).
    void at(std::chrono::steady_clock::time_point at, Eigen::Isometry3d& T_out,
            kin::Vector6& twist_out) const;
  };
  void extend(std::uint64_t cycle);
  void knot(std::chrono::steady_clock::time_point at, plant::ChannelValues& l,
            plant::ChannelValues& v);

  kin::StringPlatform platform_;
  cosim::SceneFrames frames_;
  Stream ur3_, ur5_;
  plant::StringLines lines_;
  std::chrono::steady_clock::time_point t0_;
  bool started_ = false;
};

}  // namespace petmoco::vboard
