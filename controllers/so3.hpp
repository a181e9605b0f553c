// Small SO(3) helpers: hat and vee maps, Euler angles (ZYX), frame construction.
// Reference: Lee, Leok, McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)", 2010.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace dronesim::ctrl {

/// hat(v) w = v x w.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// Inverse of hat for a skew-symmetric matrix.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }

/// Roll, pitch, yaw (intrinsic Z-Y-X: R = Rz(yaw) Ry(pitch) Rx(roll)), each in rad.
inline Eigen::Vector3d euler_zyx(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

/// Wrap an angle to (-pi, pi].
inline double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

/// Angle of the rotation between two attitudes, rad in [0, pi].
inline double rotation_angle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double c = 0.5 * ((R_a.transpose() * R_b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace dronesim::ctrl
