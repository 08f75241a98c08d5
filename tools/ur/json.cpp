// SPDX-License-Identifier: MIT
// petmoco-ur: RobotState to JSON.
#include "json.hpp"

#include <cmath>
#include <cstdio>

namespace petmoco::urtool {
namespace {

void num(std::string& s, double v) {
  if (!std::isfinite(v)) {
    s += "null";
    return;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  s += b;
}

void mode(std::string& s, int m) {
  if (m == ur::kInvalidMode) {
    s += "null";
  } else {
    s += std::to_string(m);
  }
}

void key(std::string& s, const char* k) {
  if (s.size() > 1) s += ',';
  s += '"';
  s += k;
  s += "\":";
}

void vec(std::string& s, const char* k, const std::array<double, 6>& v, bool present = true) {
  key(s, k);
  if (!present) {
    s += "null";
    return;
  }
  s += '[';
  for (std::size_t i = 0; i < 6; ++i) {
    if (i > 0) s += ',';
    num(s, v[i]);
  }
  s += ']';
}

}  // namespace

std::string stateJson(const ur::RobotState& st, const ur::ConnectionStats& stats) {
  std::string s = "{";
  key(s, "time");
  num(s, st.time_s);
  key(s, "version");
  s += '"';
  s += ur::rtVersionName(st.version);
  s += '"';
  key(s, "size");
  s += std::to_string(ur::rtPacketSize(st.version));
  vec(s, "q_actual", st.q_actual);
  vec(s, "qd_actual", st.qd_actual);
  vec(s, "q_target", st.q_target);
  vec(s, "qd_target", st.qd_target);
  vec(s, "tcp_pose", st.tcp_pose);
  vec(s, "tcp_speed", st.tcp_speed);
  vec(s, "tcp_pose_target", st.tcp_pose_target, st.has_tcp_target);
  vec(s, "tcp_speed_target", st.tcp_speed_target, st.has_tcp_target);
  key(s, "robot_mode");
  if (st.has_robot_mode) {
    mode(s, st.robot_mode);
  } else {
    s += "null";
  }
  key(s, "joint_modes");
  if (st.has_joint_modes) {
    s += '[';
    for (std::size_t i = 0; i < 6; ++i) {
      if (i > 0) s += ',';
      mode(s, st.joint_modes[i]);
    }
    s += ']';
  } else {
    s += "null";
  }
  key(s, "safety_mode");
  if (st.has_safety_mode) {
    mode(s, st.safety_mode);
  } else {
    s += "null";
  }
  key(s, "speed_scaling");
  if (st.has_speed_scaling) {
    num(s, st.speed_scaling);
  } else {
    s += "null";
  }
  key(s, "program_state");
  if (st.has_program_state) {
    mode(s, st.program_state);
  } else {
    s += "null";
  }
  key(s, "digital_input_bits");
  s += std::to_string(st.digital_input_bits);
  key(s, "stats");
  s += "{\"packets\":" + std::to_string(stats.packets) +
       ",\"missed_cycles\":" + std::to_string(stats.missed_cycles) +
       ",\"resyncs\":" + std::to_string(stats.resyncs) +
       ",\"garbage_bytes\":" + std::to_string(stats.garbage_bytes) +
       ",\"decode_errors\":" + std::to_string(stats.decode_errors) + "}";
  s += '}';
  return s;
}

}  // namespace petmoco::urtool
