// SPDX-License-Identifier: MIT
// Test doubles: a fake measurement source and a fake robot; samples of a pose from the plant.
#pragma once

#include <cmath>
#include <deque>
#include <vector>

#include "petmoco/control/io.hpp"
#include "petmoco/kin/string_platform.hpp"
#include "petmoco/plant/ideal_counts.hpp"

namespace petmoco::test {

/// Encoder samples of a pose come from the plant's count model.
using plant::idealSample;
inline control::EncoderSample sampleAt(const kin::StringPlatform& platform,
                                       const kin::Pose& T_ring_helmet, std::int64_t t_ns) {
  return idealSample(platform, T_ring_helmet, t_ns);
}

/// A source that replays prepared samples; read() fails when told to or when empty.
class FakeSource final : public control::MeasurementSource {
 public:
  bool read(control::EncoderSample& out) noexcept override {
    if (fail_next || samples.empty()) {
      fail_next = false;
      return false;
    }
    out = samples.front();
    samples.pop_front();
    return true;
  }
  std::deque<control::EncoderSample> samples;
  bool fail_next = false;
};

/// A robot that hands out prepared states and records every command.
class FakeRobot final : public control::RobotIo {
 public:
  bool waitForState(control::RobotState& out, std::int64_t) noexcept override {
    if (states.empty()) return false;
    out = states.front();
    states.pop_front();
    return true;
  }
  bool send(const control::RobotCommand& command) noexcept override {
    sent.push_back(command);
    return send_ok;
  }
  std::deque<control::RobotState> states;
  std::vector<control::RobotCommand> sent;
  bool send_ok = true;
};

}  // namespace petmoco::test
