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
#include "robot_motion.hpp"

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
/// it); knots every kKnotCycles, each from both robots' poses at that instant (RobotMotion:
/// interpolated between the packets around it, or extrapolated past the newest), cubic Hermite
/// between knots. When a packet is late, the shown instant slows down rather than run more than
/// kLeadS past the newest packet (ShownTime) and catches up afterwards: a knot far past the newest
/// packet would be moved by the next one, the strings would jump, and the board's edge-timing
/// velocity would disagree with its counts.
class RobotLines final : public plant::LineSource {
 public:
  static constexpr std::uint64_t kKnotCycles = 49152;  // 1 ms
  /// How far the strings lag the robots' packets: none, so that the virtual lab adds no
  /// measurement latency of its own. A knot past the newest packet is extrapolated (for up to one
  /// 8 ms period when the packets are on time); the next packet then moves the curve by the speed
  /// change it missed, a fraction of a count's worth of the check (VboardRobotMotion tests).
  static constexpr double kDelayS = 0.0;
  /// How far the shown instant may run past the newest packet: one 8 ms period plus 2 ms.
  static constexpr double kLeadS = 0.010;

  /// Connects to both streams and waits for their first packets.
  /// @throws NetworkError, TimeoutError (no packet within 2 s).
  RobotLines(const RobotAddress& ur3, const RobotAddress& ur5, const kin::StringPlatform& platform,
             const plant::StringEncoderConfig& encoder);

  plant::Lines linesAt(std::uint64_t cycle) override { return lines_.linesAt(cycle); }
  std::uint64_t holdUntil(std::uint64_t cycle) override { return lines_.holdUntil(cycle); }
  std::uint64_t packets() const noexcept;
  /// Knots whose instant lay past some robot's newest packet (extrapolated), and the largest lag
  /// of the shown instant behind the nominal one (s).
  std::uint64_t extrapolatedKnots() const noexcept { return extrapolated_; }
  double longestLag() const noexcept { return longest_lag_s_; }

 private:
  /// One robot's stream and its recent motion.
  struct Stream {
    std::unique_ptr<ur::RtClient> client;
    RobotMotion motion{kDelayS};
    /// Takes every packet that arrived (and, on the first call, the one the constructor waited
    /// for). `wall_s`: now, in seconds since the lines' wall-clock origin.
    void drain(double wall_s);
    void take(double wall_s);  ///< hands the newest packet to the motion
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
  std::uint64_t extrapolated_ = 0;
  double longest_lag_s_ = 0.0;
  ShownTime shown_{kLeadS};
  double wallNow() const;
};

}  // namespace petmoco::vboard
