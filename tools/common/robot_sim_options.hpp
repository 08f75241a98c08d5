// SPDX-License-Identifier: MIT
// The command-line options of the simulated UR controllers (ursim), shared by the tools that run
// the lock-step lab (CLI11).
#pragma once

#include <CLI/CLI.hpp>

#include "petmoco/ursim/controller.hpp"

namespace petmoco::tools {

/// The simulated UR controllers' command-to-motion latency and servo lag (ursim; docs/ur.md).
struct RobotSimValues {
  double latency_ms = 0.0;
  double servo_lag_ms = 4.0;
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
}
inline void applyRobotSimOptions(const RobotSimValues& v, ursim::ControllerConfig& c) {
  c.command_latency_s = v.latency_ms * 1e-3;
  c.servo_time_constant_s = v.servo_lag_ms * 1e-3;
}

}  // namespace petmoco::tools
