// SPDX-License-Identifier: MIT
// The virtual board's strings from the two robots' streams.
#include "robot_lines.hpp"

#include <algorithm>
#include <thread>

#include "petmoco/app/adapters.hpp"
#include "petmoco/error.hpp"
#include "petmoco/kin/pose.hpp"
#include "stimulus.hpp"

namespace petmoco::vboard {
namespace {

RobotAddress parseOne(const std::string& text) {
  RobotAddress a;
  const auto colon = text.find(':');
  a.host = text.substr(0, colon);
  if (a.host.empty()) throw ConfigError("--robots: empty address in '" + text + "'");
  if (colon != std::string::npos) {
    const std::string p = text.substr(colon + 1);
    char* end = nullptr;
    const long v = std::strtol(p.c_str(), &end, 10);
    if (end == p.c_str() || *end != '\0' || v < 1 || v > 65535) {
      throw ConfigError("--robots: bad port '" + p + "'");
    }
    a.port = static_cast<std::uint16_t>(v);
  }
  return a;
}

std::array<plant::StringEncoderConfig, plant::kNumChannels> encoders(
    const kin::StringPlatform& platform, const plant::StringEncoderConfig& e) {
  std::array<plant::StringEncoderConfig, plant::kNumChannels> out{};
  const kin::Vector6 nominal = platform.lengths(kin::Pose::identity());
  for (int i = 0; i < plant::kNumChannels; ++i) {
    auto& c = out[static_cast<std::size_t>(i)];
    c = e;
    if (i < kin::kNumStrings) {
      c.counts_per_mm = platform.countsPerMm()[i];
      c.zero_length_mm = nominal[i] - 0.5 / c.counts_per_mm;  // nominal is mid-count
    }
  }
  return out;
}

}  // namespace

void parseRobots(const std::string& text, RobotAddress& ur3, RobotAddress& ur5) {
  const auto comma = text.find(',');
  if (comma == std::string::npos) {
    throw ConfigError("--robots wants UR3_HOST[:PORT],UR5_HOST[:PORT], got '" + text + "'");
  }
  ur3 = parseOne(text.substr(0, comma));
  ur5 = parseOne(text.substr(comma + 1));
}

void RobotLines::Stream::take(double wall_s) {
  const ur::RobotState& p = client->latest();
  control::RobotState s;
  app::UrRobotIo::convert(p, s);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = s.tcp.rotation;
  T.translation() = s.tcp.p_m;
  motion.add(wall_s, p.time_s, T, s.tcp_twist);
}

void RobotLines::Stream::drain(double wall_s) {
  if (motion.empty() && client->hasState()) take(wall_s);  // the constructor's packet
  while (client->waitForState(std::chrono::microseconds(0))) {
    if (client->hasState()) take(wall_s);
  }
}

RobotLines::RobotLines(const RobotAddress& ur3, const RobotAddress& ur5,
                       const kin::StringPlatform& platform,
                       const plant::StringEncoderConfig& encoder)
    : platform_(platform),
      frames_(cosim::solveScene(cosim::Scene{})),
      lines_(encoders(platform, encoder)),
      wall0_(std::chrono::steady_clock::now()) {
  for (auto [stream, addr] : {std::pair<Stream*, const RobotAddress*>{&ur3_, &ur3},
                              std::pair<Stream*, const RobotAddress*>{&ur5_, &ur5}}) {
    ur::RtClientConfig c;
    c.host = addr->host;
    c.port = addr->port;
    stream->client = std::make_unique<ur::RtClient>(c);
    stream->client->connect();
    if (!stream->client->waitForState(std::chrono::microseconds(2'000'000))) {
      throw TimeoutError("--robots: no real-time packet from " + addr->host + ":" +
                         std::to_string(addr->port) + " within 2 s");
    }
    stream->drain(wallNow());
  }
  plant::ChannelValues l{}, v{};
  knot(wallNow(), l, v);
  lines_.start(l, v);
  lines_.setExtender([this](std::uint64_t cycle) { extend(cycle); });
}

std::uint64_t RobotLines::packets() const noexcept {
  return ur3_.client->stats().packets + ur5_.client->stats().packets;
}

double RobotLines::wallNow() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
}

void RobotLines::knot(double when, plant::ChannelValues& l, plant::ChannelValues& v) {
  Eigen::Isometry3d T3, T5;
  kin::Vector6 v3, v5;
  ur3_.motion.at(when, shown_.lag(), T3, v3);
  ur5_.motion.at(when, shown_.lag(), T5, v5);
  const Eigen::Isometry3d Th = frames_.T_world_ur3 * T3;
  const Eigen::Matrix3d& R3 = frames_.T_world_ur3.linear();
  const Eigen::Vector3d vh = R3 * v3.head<3>(), wh = R3 * v3.tail<3>();
  const Eigen::Matrix3d R5t = T5.linear().transpose();
  const Eigen::Vector3d d = Th.translation() - T5.translation();
  kin::Pose rel;
  rel.translation_mm = 1e3 * (R5t * d);
  rel.rotation = R5t * Th.linear();
  kin::Vector6 tw;
  tw.head<3>() = 1e3 * (R5t * (vh - v5.head<3>() - v5.tail<3>().cross(d)));
  tw.tail<3>() = R5t * (wh - v5.tail<3>());
  kin::Vector6 lengths;
  kin::Matrix6 J;
  platform_.lengthsAndJacobian(rel, lengths, J);
  const kin::Vector6 rates = shown_.rate() * (J * tw);  // per second of board time
  l.fill(100.0);
  v.fill(0.0);
  for (int i = 0; i < kin::kNumStrings; ++i) {
    l[static_cast<std::size_t>(i)] = lengths[i];
    v[static_cast<std::size_t>(i)] = rates[i];
  }
}

void RobotLines::extend(std::uint64_t cycle) {
  const double now = wallNow();
  if (!started_) {
    t0_s_ = now;
    started_ = true;
  }
  ur3_.drain(now);
  ur5_.drain(now);
  while (lines_.horizon() <= cycle) {
    const std::uint64_t next = (lines_.horizon() / kKnotCycles + 1) * kKnotCycles;
    const double when = t0_s_ + static_cast<double>(next) / kSysclkHz;
    ur3_.motion.advance(when);
    ur5_.motion.advance(when);
    const double lag = shown_.step(
        static_cast<double>(kKnotCycles) / kSysclkHz,
        std::min(ur3_.motion.reach(when, shown_.lag()), ur5_.motion.reach(when, shown_.lag())));
    if (std::min(ur3_.motion.reach(when, lag), ur5_.motion.reach(when, lag)) < 0.0) ++extrapolated_;
    longest_lag_s_ = std::max(longest_lag_s_, lag);
    plant::ChannelValues l{}, v{};
    knot(when, l, v);
    lines_.extendTo(next, l, v);
  }
}

}  // namespace petmoco::vboard
