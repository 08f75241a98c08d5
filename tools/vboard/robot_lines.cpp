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
  if (!history.empty() && !(p.time_s > history.back().time_s)) return;  // not a newer packet
  control::RobotState s;
  app::UrRobotIo::convert(p, s);
  Sample x;
  x.time_s = p.time_s;
  x.offset_s = wall_s - p.time_s;
  x.T.linear() = s.tcp.rotation;
  x.T.translation() = s.tcp.p_m;
  x.twist = s.tcp_twist;
  history.push_back(x);
  while (history.size() > 2 && history.front().time_s < x.time_s - 1.0) history.pop_front();
}

void RobotLines::Stream::drain(double wall_s) {
  if (history.empty() && client->hasState()) take(wall_s);  // the constructor's packet
  while (client->waitForState(std::chrono::microseconds(0))) {
    if (client->hasState()) take(wall_s);
  }
  if (history.empty()) return;
  offset_s = history.back().offset_s;
  for (const Sample& h : history) offset_s = std::min(offset_s, h.offset_s);
}

void RobotLines::Stream::at(double wall_s, Eigen::Isometry3d& T_out,
                            kin::Vector6& twist_out) const {
  const double t = wall_s - offset_s;  // on the controller's clock
  auto it = std::upper_bound(history.begin(), history.end(), t,
                             [](double v, const Sample& h) { return v < h.time_s; });
  const std::size_t i =
      it == history.begin() ? 0 : static_cast<std::size_t>(it - history.begin()) - 1;
  const Sample& s = history[i];
  const double dt = std::clamp(t - s.time_s, 0.0, 0.05);
  // The twist's rate of change: towards the next packet when t lies between two packets, from the
  // previous one past the newest packet (held for one 8 ms period at most, then constant speed),
  // so that the knots do not jump by the speed change of a period when the next packet comes in.
  kin::Vector6 accel = kin::Vector6::Zero();
  double dt_a = 0.0;
  if (i + 1 < history.size()) {
    const Sample& n = history[i + 1];
    accel = (n.twist - s.twist) / (n.time_s - s.time_s);
    dt_a = std::min(dt, n.time_s - s.time_s);
  } else if (i > 0) {
    const Sample& p = history[i - 1];
    accel = (s.twist - p.twist) / (s.time_s - p.time_s);
    dt_a = std::min(dt, 0.008);
  }
  const kin::Vector6 moved = dt * s.twist + accel * (dt_a * (dt - 0.5 * dt_a));
  T_out = s.T;
  T_out.translation() += moved.head<3>();
  T_out.linear() = kin::expSo3(moved.tail<3>()) * s.T.linear();
  twist_out = s.twist + dt_a * accel;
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
  ur3_.at(when, T3, v3);
  ur5_.at(when, T5, v5);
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
  const kin::Vector6 rates = J * tw;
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
    plant::ChannelValues l{}, v{};
    knot(t0_s_ + static_cast<double>(next) / kSysclkHz, l, v);
    lines_.extendTo(next, l, v);
  }
}

}  // namespace petmoco::vboard
