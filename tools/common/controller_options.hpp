// SPDX-License-Identifier: MIT
// The command-line options of the controllers, shared by petmoco-track, petmoco-replay and
// petmoco-experiment so the same thing has the same name and default everywhere (CLI11).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <map>
#include <string>

#include "petmoco/app/encoder_interface.hpp"
#include "petmoco/app/head_replay_loop.hpp"
#include "petmoco/app/ur5_loop.hpp"
#include "petmoco/control/head_replay.hpp"

namespace petmoco::tools {

/// Values the options write into (angles and times as the command line takes them).
struct ControllerOptionValues {
  double kp = NAN;         ///< --kp: both K_p (NaN: not given)
  double stale_ms = 40.0;  ///< set from SafetyConfig by addCompensationOptions()
  double delta_r_max_deg = 14.0;
  std::string rate_source = "board-velocity";
  std::string estimator = "moving-average";
  std::string controller = "equation-1";
  double predictive_latency_ms = 0.0;
  double predictive_servo_lag_ms = 4.0;
};

/// The UR5 compensation (equation 1, its limits and the safety stops) and the encoder interface.
inline void addCompensationOptions(CLI::App& app, app::Ur5LoopConfig& ur5,
                                   app::EncoderInterfaceConfig& enc, ControllerOptionValues& v) {
  auto& c = ur5.compensation;
  auto& s = ur5.safety;
  v.delta_r_max_deg = c.delta_r_max_deg;
  v.stale_ms = static_cast<double>(s.max_measurement_age_ns) * 1e-6;
  app.add_option("--kp", v.kp, "K_p (1/s) of equation 1 on translation and rotation (sets both)")
      ->check(CLI::Range(0.0, 100.0))
      ->default_str("");
  app.add_option("--kp-translation", c.kp_translation_per_s,
                 "K_p (1/s) on the translational error (the paper gives no value)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--kp-rotation", c.kp_rotation_per_s, "K_p (1/s) on the rotational error")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--delta-t-max", c.delta_t_max_mm, "delta^T_max of K_e^T, mm (paper: 20)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--delta-r-max", c.delta_r_max_deg, "delta^R_max of K_e^R, deg (paper: 14)")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  app.add_option("--filter-window", enc.filter_window,
                 "Moving-average window of e_x and e_x_dot, samples at 1 kHz (paper: 30)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--rate-source", v.rate_source,
                 "String rates: board-velocity (4/period, the paper), board-predicted, difference")
      ->check(CLI::IsMember({"board-velocity", "board-predicted", "difference"}))
      ->capture_default_str();
  app.add_option("--estimator", v.estimator,
                 "Head estimator: moving-average (the paper's 30-sample average) or "
                 "edge-timing-kalman (a Kalman filter per string over counts and edge timing)")
      ->check(CLI::IsMember({"moving-average", "edge-timing-kalman"}))
      ->capture_default_str();
  app.add_option("--controller", v.controller,
                 "UR5 law: equation-1 (the paper) or predictive (robot-latency and head "
                 "prediction, docs/control.md)")
      ->check(CLI::IsMember({"equation-1", "predictive"}))
      ->capture_default_str();
  auto& p = ur5.predictive;
  v.predictive_latency_ms = p.robot.command_latency_s * 1e3;
  v.predictive_servo_lag_ms = p.robot.servo_time_constant_s * 1e3;
  app.add_option("--predictive-kp-translation", p.kp_translation_per_s,
                 "predictive: gain (1/s) on the predicted translational difference")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--predictive-kp-rotation", p.kp_rotation_per_s,
                 "predictive: gain (1/s) on the predicted rotational difference")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  app.add_option("--predictive-latency-ms", v.predictive_latency_ms,
                 "predictive: the robot model's extra command-to-motion latency, ms")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--predictive-servo-lag-ms", v.predictive_servo_lag_ms,
                 "predictive: the robot model's servo lag (first-order time constant), ms")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--speedl-a", ur5.speedl_acceleration_m_s2, "speedl a of the UR5, m/s^2")
      ->check(CLI::Range(0.01, 40.0))
      ->capture_default_str();
  app.add_option("--speedl-t", ur5.speedl_time_s, "speedl t of the UR5, s")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--stop-a", ur5.stop_acceleration_m_s2, "stopl a of the UR5, m/s^2")
      ->check(CLI::Range(0.01, 40.0))
      ->capture_default_str();
  app.add_option("--max-speed", s.max_tcp_speed_m_s, "Commanded TCP speed clamp, m/s")
      ->check(CLI::Range(0.0, 3.0))
      ->capture_default_str();
  app.add_option("--max-accel", s.max_tcp_accel_m_s2, "Commanded TCP acceleration clamp, m/s^2")
      ->check(CLI::Range(0.0, 150.0))
      ->capture_default_str();
  app.add_option("--stale-ms", v.stale_ms, "Stop when the newest measurement is older, ms")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
}

/// Applies what addCompensationOptions() parsed. Returns false (with `error`) for a bad value.
inline bool applyCompensationOptions(const ControllerOptionValues& v, app::Ur5LoopConfig& ur5,
                                     app::EncoderInterfaceConfig& enc) {
  if (std::isfinite(v.kp)) {
    ur5.compensation.kp_translation_per_s = v.kp;
    ur5.compensation.kp_rotation_per_s = v.kp;
  }
  ur5.safety.max_measurement_age_ns = static_cast<std::int64_t>(std::llround(v.stale_ms * 1e6));
  enc.rate_source = v.rate_source == "board-predicted" ? app::RateSource::kBoardPredicted
                    : v.rate_source == "difference"    ? app::RateSource::kDifference
                                                       : app::RateSource::kBoardVelocity;
  enc.estimator = v.estimator == "edge-timing-kalman" ? app::Estimator::kEdgeTimingKalman
                                                      : app::Estimator::kMovingAverage;
  ur5.controller = v.controller == "predictive" ? app::Ur5Controller::kPredictive
                                                : app::Ur5Controller::kPaperEquation1;
  ur5.predictive.robot.command_latency_s = v.predictive_latency_ms * 1e-3;
  ur5.predictive.robot.servo_time_constant_s = v.predictive_servo_lag_ms * 1e-3;
  return true;
}

/// The UR3 head replay (the paper's UR3 controller).
inline void addReplayOptions(CLI::App& app, control::HeadReplayConfig& replay,
                             app::HeadReplayLoopConfig& loop) {
  app.add_option("--replay-kp", replay.kp_translation_per_s,
                 "K_p (1/s) of the UR3 head replay (the paper gives no value)")
      ->check(CLI::Range(0.0, 100.0))
      ->each(
          [&replay](const std::string&) { replay.kp_rotation_per_s = replay.kp_translation_per_s; })
      ->capture_default_str();
  app.add_option("--replay-a", loop.speedl_acceleration_m_s2, "speedl a of the UR3 replay, m/s^2")
      ->check(CLI::Range(0.01, 40.0))
      ->capture_default_str();
  app.add_option("--replay-t", loop.speedl_time_s, "speedl t of the UR3 replay, s")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
}

}  // namespace petmoco::tools
