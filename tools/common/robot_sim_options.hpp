// SPDX-License-Identifier: MIT
// The command-line options of the simulated UR controllers (ursim), shared by the tools that run
// the lock-step lab (CLI11).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "petmoco/cosim/lab.hpp"
#include "petmoco/ursim/controller.hpp"

namespace petmoco::tools {

/// The simulated UR controllers' command-to-motion latency and servo lag (ursim; docs/ur.md).
struct RobotSimValues {
  double latency_ms = 0.0;
  double servo_lag_ms = 4.0;
  std::string robot_interface = "rt";
};
inline void addRobotSimOptions(CLI::App& app, RobotSimValues& v) {
  app.add_option("--latency-ms", v.latency_ms,
                 "Simulated command-to-motion latency of the UR controllers, ms")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--servo-lag-ms", v.servo_lag_ms,
                 "Simulated servo lag (first-order time constant) of the UR joints, ms")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--robot-interface", v.robot_interface,
                 "How the UR5 loop reaches the UR5: rt (the real-time interface, 125 Hz CB3, the "
                 "paper) or rtde (RTDE and the register-driven control program, 500 Hz e-Series; "
                 "docs/ur.md)")
      ->check(CLI::IsMember({"rt", "rtde"}))
      ->capture_default_str();
}
/// The lab's UR5 interface from --robot-interface (rtde: cosim::useRtde, 500 Hz).
inline void applyRobotInterface(const RobotSimValues& v, cosim::LabConfig& lab) {
  cosim::RobotInterface which = cosim::RobotInterface::kRealTime;
  cosim::parseRobotInterface(v.robot_interface, which);
  if (which == cosim::RobotInterface::kRtde) cosim::useRtde(lab);
}
inline void applyRobotSimOptions(const RobotSimValues& v, ursim::ControllerConfig& c) {
  c.command_latency_s = v.latency_ms * 1e-3;
  c.servo_time_constant_s = v.servo_lag_ms * 1e-3;
}

}  // namespace petmoco::tools
