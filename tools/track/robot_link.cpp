// SPDX-License-Identifier: MIT
// RobotLink: the real-time client, or RTDE set-up, control program upload and its final stop.
#include "robot_link.hpp"

#include <cstdio>
#include <exception>
#include <string>
#include <utility>

#include "petmoco/error.hpp"
#include "petmoco/ur/rt_client.hpp"
#include "petmoco/ur/rtde_client.hpp"
#include "petmoco/ur/rtde_program.hpp"
#include "petmoco/ur/rtde_protocol.hpp"
#include "petmoco/ur/tcp_stream.hpp"

namespace petmoco::track {
namespace {

using Clock = std::chrono::steady_clock;

std::string where(const std::string& host, std::uint16_t port) {
  return host + ":" + std::to_string(port);
}

}  // namespace

RobotLink::RobotLink(RobotLinkOptions options) : o_(std::move(options)) {}

RobotLink::~RobotLink() = default;

void RobotLink::connect() {
  if (!o_.rtde) {
    ur::RtClientConfig rc;
    rc.host = o_.host;
    rc.port = o_.script_port;
    rc.limits = o_.limits;
    rt_ = std::make_unique<ur::RtClient>(rc);
    rt_->connect();
    if (!rt_->waitForState(std::chrono::microseconds(1'000'000))) {
      throw TimeoutError("no real-time packet from " + where(o_.host, o_.script_port) +
                         " within 1 s");
    }
    return;
  }
  stream_ = std::make_unique<ur::TcpStream>();
  stream_->connect(o_.host, o_.rtde_port, std::chrono::milliseconds(2000));
  ur::RtdeClientConfig rc;
  rc.frequency_hz = o_.rtde_frequency_hz;
  rc.limits = o_.limits;
  rtde_ = std::make_unique<ur::RtdeClient>(*stream_, rc);
  rtde_->configure();
}

void RobotLink::arm() {
  if (!rtde_) return;
  rtde_->start();
  startProgram();
}

void RobotLink::startProgram() {
  ur::StopL hold;
  hold.deceleration = o_.stop_deceleration_m_s2;
  // The registers hold a stop before the program reads them first, and the watchdog's register
  // is written from the start.
  const std::int32_t first = rtde_->nextSequence();
  if (!rtde_->send(ur::Command{hold})) {
    throw NetworkError("rtde: the first register write to " + where(o_.host, o_.rtde_port) +
                       " failed");
  }
  const double step_s = 1.0 / o_.rtde_frequency_hz;
  ur::sendProgram(o_.host, o_.script_port,
                  ur::rtde::formatControlScript(o_.rtde_watchdog_hz, step_s),
                  std::chrono::milliseconds(2000));
  armed_ = true;
  const auto deadline = Clock::now() + o_.program_start_timeout;
  for (;;) {
    if (rtde_->waitForState(std::chrono::microseconds(20'000))) {
      // Every package answered, as in the loop: the watchdog sees its register change.
      if (!rtde_->send(ur::Command{hold})) {
        throw NetworkError("rtde: a register write to " + where(o_.host, o_.rtde_port) + " failed");
      }
      if (rtde_->latest().runtime_state == ur::rtde::runtime_state::kPlaying &&
          rtde_->acknowledged() >= first) {
        return;
      }
    } else if (!stream_->isOpen()) {
      throw NetworkError("rtde: the controller at " + where(o_.host, o_.rtde_port) +
                         " closed the connection");
    }
    if (Clock::now() >= deadline) {
      const std::string text = rtde_->lastText();
      throw TimeoutError(
          "rtde: the control program sent to " + where(o_.host, o_.script_port) +
          " did not play within " + std::to_string(o_.program_start_timeout.count()) +
          " ms (runtime_state " +
          (rtde_->hasState() ? std::to_string(rtde_->latest().runtime_state) : std::string("?")) +
          ", acknowledged " + std::to_string(rtde_->acknowledged()) +
          (text.empty() ? "" : ", last controller message '") + text + (text.empty() ? "" : "'") +
          "; an e-Series obeys URScript only in Remote Control mode)");
    }
  }
}

bool RobotLink::rearm(std::string& why) noexcept {
  if (!rtde_ || !armed_) return true;
  if (rtde_->hasState() && rtde_->latest().runtime_state == ur::rtde::runtime_state::kPlaying) {
    return true;
  }
  try {
    startProgram();
    ++restarts_;
    return true;
  } catch (const std::exception& e) {
    why = std::string("the control program could not be started again: ") + e.what();
    return false;
  }
}

bool RobotLink::disarm(std::string& why) noexcept {
  if (!rtde_) return true;
  bool ok = true;
  if (armed_) {
    // A new program replaces the control program: the robot decelerates by stopl and the program
    // (and its watchdog) ends.
    try {
      ur::StopL stop;
      stop.deceleration = o_.stop_deceleration_m_s2;
      ur::sendProgram(o_.host, o_.script_port,
                      ur::formatCommandString(ur::Command{stop}, o_.limits),
                      std::chrono::milliseconds(500));
    } catch (const std::exception& e) {
      why = std::string("the final stopl could not be sent (the program's watchdog stops it): ") +
            e.what();
      ok = false;
    }
    armed_ = false;
  }
  stream_->close();
  return ok;
}

ur::RobotConnection& RobotLink::connection() noexcept {
  if (rtde_) return *rtde_;
  return *rt_;
}

bool RobotLink::open() const noexcept {
  if (rtde_) return stream_->isOpen();
  return rt_ && rt_->connected();
}

std::string RobotLink::describe() const {
  if (!rtde_) return "real-time interface " + where(o_.host, o_.script_port);
  const auto& v = rtde_->controllerVersion();
  char buf[160];
  std::snprintf(buf, sizeof buf, "RTDE %s (URControl %u.%u.%u, %.0f Hz), control program to %s",
                where(o_.host, o_.rtde_port).c_str(), v.major, v.minor, v.bugfix,
                o_.rtde_frequency_hz, where(o_.host, o_.script_port).c_str());
  return buf;
}

}  // namespace petmoco::track
