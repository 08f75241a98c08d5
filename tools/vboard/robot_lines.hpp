// SPDX-License-Identifier: MIT
// The virtual board's strings from two robots' real-time streams (the virtual lab, closed): the
// UR3 carries the helmet and the UR5 the ring, in the lab's scene; each string's length is the IK
// of the relative pose with the same geometry the host uses.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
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
/// it); knots every kKnotCycles, each from each robot's packet before the knot's instant (on the
/// robot's clock) moved on with its reported speed and that speed's rate of change (at most
/// 50 ms), cubic Hermite between knots.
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
  /// One robot's stream and its recent motion. The knots are placed on the robot's own clock
  /// (the packets' controller time), mapped to wall time by the smallest receive-minus-controller
  /// time seen over the last second (the packet cannot arrive before it was sent): so a knot for
  /// an instant in the past (the board running behind wall time) uses the packets around that
  /// instant, not the newest one.
  struct Stream {
    struct Sample {
      double time_s = 0.0;    ///< controller time
      double offset_s = 0.0;  ///< wall time of receipt (since wall0) minus controller time
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      kin::Vector6 twist = kin::Vector6::Zero();
    };
    std::unique_ptr<ur::RtClient> client;
    std::deque<Sample> history;  ///< oldest first, the last second
    double offset_s = 0.0;       ///< the wall-minus-controller time used
    /// Takes every packet that arrived (and, on the first call, the one the constructor waited
    /// for). `wall_s`: now, in seconds since the lines' wall-clock origin.
    void drain(double wall_s);
    void take(double wall_s);  ///< appends the newest packet if it is newer than the history
    /// The TCP pose and twist at `wall_s`: from the packet before that instant, moved on with its
    /// reported speed and the speed's rate of change (at most 50 ms past the newest packet).
    void at(double wall_s, Eigen::Isometry3d& T_out, kin::Vector6& twist_out) const;
  };
  void extend(std::uint64_t cycle);
  void knot(double wall_s, plant::ChannelValues& l, plant::ChannelValues& v);

  kin::StringPlatform platform_;
  cosim::SceneFrames frames_;
  Stream ur3_, ur5_;
  plant::StringLines lines_;
  std::chrono::steady_clock::time_point wall0_;  ///< origin of the streams' wall times
  double t0_s_ = 0.0;  ///< wall time (since wall0_) of board cycle 0: the first query
  bool started_ = false;
  double wallNow() const;
};

}  // namespace petmoco::vboard
