// SPDX-License-Identifier: MIT
// UR5 (CB3) and UR3 arms: DH tables, forward kinematics, geometric Jacobian, joint limits.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string_view>

namespace petmoco::ursim {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

enum class RobotModel : std::uint8_t { kUr5, kUr3 };

/// Parses "ur5" / "ur3"; false otherwise.
bool parseRobotModel(std::string_view text, RobotModel& out) noexcept;
std::string_view robotModelName(RobotModel model) noexcept;

/// Standard DH parameters (theta offsets all 0) and limits of one arm.
struct RobotSpec {
  RobotModel model = RobotModel::kUr5;
  std::array<double, 6> d{};                ///< m
  std::array<double, 6> a{};                ///< m
  std::array<double, 6> alpha{};            ///< rad
  std::array<double, 6> max_joint_speed{};  ///< rad/s
  std::array<double, 6> q_min{};            ///< rad
  std::array<double, 6> q_max{};            ///< rad
  std::array<double, 6> q_home{};           ///< A well-conditioned start pose, rad.
};

/// UR5 CB3: d1 0.089159, a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823 m, 180 deg/s
/// every joint, +-360 deg (UR5 user manual, ros-industrial universal_robot ur_description). UR3: d1
/// 0.1519, a2 -0.24365, a3 -0.21325, d4 0.11235, d5 0.08535, d6 0.0819 m (UR's DH article), 180
/// deg/s base/shoulder/ elbow and 360 deg/s wrists (UR3 data sheet), +-360 deg.
const RobotSpec& robotSpec(RobotModel model) noexcept;

/// Kinematics of one arm with a tool: the TCP is `tool` in the flange frame (UR's TCP
/// configuration, set_tcp(p[x, y, z, rx, ry, rz])); identity makes the flange the TCP.
class UrKinematics {
 public:
  explicit UrKinematics(const RobotSpec& spec,
                        const Eigen::Isometry3d& tool = Eigen::Isometry3d::Identity()) noexcept
      : spec_(spec), tool_(tool) {}

  /// Base-to-TCP transform (positions in m).
  Eigen::Isometry3d forward(const Vector6& q) const noexcept;
  /// Base-to-flange transform.
  Eigen::Isometry3d flange(const Vector6& q) const noexcept;
  /// Geometric Jacobian in the base frame: [v; w] = J(q) qd, v of the TCP origin.
  Matrix6 jacobian(const Vector6& q) const noexcept;
  /// The same for the flange origin.
  Matrix6 flangeJacobian(const Vector6& q) const noexcept;
  /// sigma_max / sigma_min of the flange Jacobian (infinity when singular): a property of the
  /// arm's pose, whatever the tool.
  double conditionNumber(const Vector6& q) const noexcept;

  const RobotSpec& spec() const noexcept { return spec_; }
  const Eigen::Isometry3d& tool() const noexcept { return tool_; }

 private:
  Matrix6 jacobianAt(const Vector6& q, const Eigen::Vector3d& point_in_flange) const noexcept;
  RobotSpec spec_;
  Eigen::Isometry3d tool_;
};

/// The transform of a UR pose vector (x, y, z, rx, ry, rz; rotation vector), as set_tcp takes it.
Eigen::Isometry3d fromToolVector(const std::array<double, 6>& pose) noexcept;

/// UR tool_vector: (x, y, z, rx, ry, rz) with a rotation vector.
std::array<double, 6> toToolVector(const Eigen::Isometry3d& T) noexcept;

}  // namespace petmoco::ursim
