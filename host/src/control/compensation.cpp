// SPDX-License-Identifier: MIT
// Equation 1 of the paper: x_dot_c = K_p e_x + diag(K_e^T I3, K_e^R I3) (x_dot_m + e_x_dot).
#include "petmoco/control/compensation.hpp"

#include <cmath>

namespace petmoco::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMmPerM = 1000.0;

}  // namespace

double exponentialGain(double delta, double delta_max) noexcept {
  if (!(delta >= 0.0)) return 0.0;  // negative or NaN
  if (!(delta_max > 0.0)) return 1.0;
  if (delta >= delta_max) return 1.0;
  const double r = delta / delta_max;
  return r * std::exp(r - 1.0);
}

CompensationTerms computeCompensation(const Vector6& e_x, const Vector6& e_xdot,
                                      const RobotState& robot,
                                      const CompensationConfig& config) noexcept {
  CompensationTerms out;
  const Eigen::Matrix3d R_base_ring = robot.tcp.rotation * config.R_tcp_ring;
  // Lever arm from the TCP to the ring origin, base frame (m).
  const Eigen::Vector3d r_m = robot.tcp.rotation * config.p_tcp_ring_m;

  const Eigen::Vector3d t_ring_mm = e_x.head<3>();
  const Eigen::Vector3d rot_ring = e_x.tail<3>();
  out.e_x.head<3>() = R_base_ring * t_ring_mm / kMmPerM;
  out.e_x.tail<3>() = R_base_ring * rot_ring;
  out.e_xdot.head<3>() = R_base_ring * e_xdot.head<3>() / kMmPerM;
  out.e_xdot.tail<3>() = R_base_ring * e_xdot.tail<3>();

  const Eigen::Vector3d omega_m = robot.tcp_twist.tail<3>();
  out.xdot_m.head<3>() = robot.tcp_twist.head<3>() + omega_m.cross(r_m);
  out.xdot_m.tail<3>() = omega_m;
  out.xdot_d = out.xdot_m + out.e_xdot;

  out.delta_t_mm = t_ring_mm.norm();
  out.delta_r_deg = rot_ring.norm() * 180.0 / kPi;
  out.k_e_t = exponentialGain(out.delta_t_mm, config.delta_t_max_mm);
  out.k_e_r = exponentialGain(out.delta_r_deg, config.delta_r_max_deg);

  out.xdot_c.head<3>() =
      config.kp_translation_per_s * out.e_x.head<3>() + out.k_e_t * out.xdot_d.head<3>();
  out.xdot_c.tail<3>() =
      config.kp_rotation_per_s * out.e_x.tail<3>() + out.k_e_r * out.xdot_d.tail<3>();

  // The TCP moves with the ring as one rigid body: v_tcp = v_ring - omega x r.
  const Eigen::Vector3d omega_c = out.xdot_c.tail<3>();
  out.tcp_twist.head<3>() = out.xdot_c.head<3>() - omega_c.cross(r_m);
  out.tcp_twist.tail<3>() = omega_c;
  return out;
}

}  // namespace petmoco::control
