// Inner loop: body torque from the attitude error.
//
// Geometric (Lee, Leok, McClamroch 2010, eq. (16)-(17)):
//   e_R = 1/2 (R_d^T R - R^T R_d)^vee
//   e_w = w - R^T R_d w_d
//   tau = -k_R e_R - k_w e_w + w x J w - J (hat(w) R^T R_d w_d - R^T R_d wdot_d)
// Euler-angle PD (the naive alternative the lesson warns about; ZYX angles, body rates
// used as if they were Euler-angle rates):
//   tau = J (k_R/J_ii (eul_d - eul) - k_w/J_ii w)   i.e. tau_i = k_R,i (eul_d - eul)_i - k_w,i w_i
// Gains k_R in N*m/rad and k_w in N*m/(rad/s), per body axis.
#pragma once

#include "controllers/types.hpp"

namespace dronesim::ctrl {

struct AttitudeGains {
  Eigen::Vector3d k_R{0.8, 0.8, 0.3};     ///< N*m/rad
  Eigen::Vector3d k_w{0.12, 0.12, 0.08};  ///< N*m/(rad/s)
};

struct AttitudeErrors {
  Eigen::Vector3d e_R = Eigen::Vector3d::Zero();  ///< rotation error (body frame)
  Eigen::Vector3d e_w = Eigen::Vector3d::Zero();  ///< angular-rate error, rad/s
};

/// Lee's e_R and e_w for R = R_WB, desired R_d and desired body rate w_d.
AttitudeErrors attitude_errors(const Eigen::Matrix3d& R, const Eigen::Vector3d& w_B, const Eigen::Matrix3d& R_d,
                               const Eigen::Vector3d& w_d);

/// Geometric attitude control on SO(3).
Eigen::Vector3d geometric_torque(const AttitudeGains& gains, const Eigen::Matrix3d& J, const Eigen::Matrix3d& R, const Eigen::Vector3d& w_B,
                                 const Eigen::Matrix3d& R_d, const Eigen::Vector3d& w_d, const Eigen::Vector3d& wdot_d);

/// Euler-angle PD attitude control (for comparison only).
Eigen::Vector3d euler_pd_torque(const AttitudeGains& gains, const Eigen::Matrix3d& R, const Eigen::Vector3d& w_B,
                                const Eigen::Matrix3d& R_d, const Eigen::Vector3d& w_d);

}  // namespace dronesim::ctrl
