// Control allocation for a quadrotor, derived from the rotor geometry of the model.
//
// With u_i = w_i |w_i| (signed squared rotor speed, (rad/s)^2), rotor position r_i (body, from
// the COM) and spin sign s_i, thrust T_i = c_f u_i along body z gives
//   [f, tau_x, tau_y, tau_z]^T = Fbar u,   Fbar column i = [c_f, c_f y_i, -c_f x_i, s_i c_d]
// (tau = r_i x T_i e3 plus the reaction torque s_i c_d u_i about z). For the "+" layout of
// seed_quad this is the lesson's matrix exactly.
//
// Saturation policy (attitude first, as in the Crazyflie and PX4 mixers):
//   1. roll/pitch torque is kept in full if any collective thrust can carry it, otherwise it is
//      scaled down (largest feasible fraction, found by bisection);
//   2. the collective thrust is moved as little as possible along Fbar^-1 e1 (a pure-thrust
//      change, torques untouched) to bring every rotor inside [u_min, u_max];
//   3. yaw torque is added with the largest feasible fraction in [0, 1].
// Any change from the requested wrench sets `saturated`, which the controller uses for anti-windup.
#pragma once

#include <Eigen/Dense>

namespace dronesim {

struct Allocation {
  Eigen::Vector4d w_cmd = Eigen::Vector4d::Zero();     ///< rotor speed commands, rad/s
  Eigen::Vector4d u = Eigen::Vector4d::Zero();         ///< signed squared speeds, (rad/s)^2
  Eigen::Vector4d achieved = Eigen::Vector4d::Zero();  ///< [f, tau] the rotors will produce
  bool saturated = false;                              ///< the request had to be changed
};

class Mixer {
 public:
  Mixer() = default;
  /// positions_B: rotor positions (columns, m); spins: +1 or -1; speed limits in rad/s (w_min >= 0).
  Mixer(const Eigen::Matrix<double, 3, 4>& positions_B, const Eigen::Vector4d& spins, double c_f, double c_d, double w_min, double w_max);

  const Eigen::Matrix4d& matrix() const { return F_; }       ///< Fbar
  const Eigen::Matrix4d& inverse() const { return F_inv_; }  ///< Fbar^-1

  /// Wrench [f (N), tau_B (N*m)] to rotor speed commands, with the saturation policy above.
  Allocation allocate(const Eigen::Vector4d& wrench) const;

  /// Signed square root: rotor speed from u = w |w|.
  static Eigen::Vector4d speeds_from_u(const Eigen::Vector4d& u);

 private:
  bool thrust_window(const Eigen::Vector4d& u, double& lo, double& hi) const;

  Eigen::Matrix4d F_ = Eigen::Matrix4d::Identity();       ///< Fbar
  Eigen::Matrix4d F_inv_ = Eigen::Matrix4d::Identity();   ///< Fbar^-1
  Eigen::Vector4d thrust_dir_ = Eigen::Vector4d::Ones();  ///< Fbar^-1 e1: u per newton of thrust
  double u_min_ = 0.0;                                    ///< w_min |w_min|
  double u_max_ = 0.0;                                    ///< w_max |w_max|
};

}  // namespace dronesim
