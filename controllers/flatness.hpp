// Feed-forward from a trajectory, in one place: the differential-flatness relations between a
// reference's derivatives (a, j: from engine/world.cpp's trajectory sampling into Setpoint a_W,
// j_W, yaw_rate) and what the vehicle must do to follow them (Mellinger and Kumar 2011).
//
//   thrust vector     f = m (g e3 + a)                      (position_control: plus the PID's correction)
//   its axis          b3 = f / |f|, thrust f . b3
//   the axis turns at h = d b3 / dt = (m / f . b3) (j - (b3 . j) b3)
//   body rates        w = (-h . b2, h . b1, psi_dot b3_z)     (the cascaded loop's w_d, geometric law)
//
// Linearised at hover in the yaw frame (LQR's reference state, small angles):
//   tilt  (roll, pitch) = (-a_y, a_x) / g,   thrust m a_z
//   rates (p, q, r)     = (-j_y, j_x) / g,  psi_dot
#pragma once

#include <Eigen/Dense>

namespace dronesim::ctrl {

/// Body rates that follow the jerk `j_W` (and the yaw rate) with the attitude R_d and thrust
/// f = f_W . b3 (N) of a vehicle of `mass` kg. Below `min_thrust` the axis is taken as still
/// (h = 0): with no thrust, jerk cannot turn it.
inline Eigen::Vector3d flat_body_rates(const Eigen::Matrix3d& R_d, double thrust, double mass, const Eigen::Vector3d& j_W, double yaw_rate,
                                       double min_thrust) {
  const Eigen::Vector3d b1 = R_d.col(0), b2 = R_d.col(1), b3 = R_d.col(2);
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  if (thrust > min_thrust) h = mass / thrust * (j_W - b3.dot(j_W) * b3);
  return Eigen::Vector3d(-h.dot(b2), h.dot(b1), yaw_rate * b3.z());
}

/// The hover-linearised reference attitude (roll, pitch, 0) of an acceleration a (yaw frame).
inline Eigen::Vector3d hover_tilt(const Eigen::Vector3d& a, double g) { return Eigen::Vector3d(-a.y() / g, a.x() / g, 0.0); }

/// The hover-linearised reference body rates of a jerk j (yaw frame) and a yaw rate.
inline Eigen::Vector3d hover_rates(const Eigen::Vector3d& j, double yaw_rate, double g) {
  return Eigen::Vector3d(-j.y() / g, j.x() / g, yaw_rate);
}

}  // namespace dronesim::ctrl
