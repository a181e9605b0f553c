#include "controllers/attitude_control.hpp"

#include "controllers/so3.hpp"

namespace dronesim::ctrl {

AttitudeErrors attitude_errors(const Eigen::Matrix3d& R, const Eigen::Vector3d& w_B, const Eigen::Matrix3d& R_d,
                               const Eigen::Vector3d& w_d) {
  AttitudeErrors e;
  e.e_R = 0.5 * vee(R_d.transpose() * R - R.transpose() * R_d);
  e.e_w = w_B - R.transpose() * R_d * w_d;
  return e;
}

Eigen::Vector3d geometric_torque(const AttitudeGains& gains, const Eigen::Matrix3d& J, const Eigen::Matrix3d& R, const Eigen::Vector3d& w_B,
                                 const Eigen::Matrix3d& R_d, const Eigen::Vector3d& w_d, const Eigen::Vector3d& wdot_d) {
  const AttitudeErrors e = attitude_errors(R, w_B, R_d, w_d);
  const Eigen::Matrix3d RtRd = R.transpose() * R_d;
  return -gains.k_R.cwiseProduct(e.e_R) - gains.k_w.cwiseProduct(e.e_w) + w_B.cross(J * w_B) - J * (hat(w_B) * RtRd * w_d - RtRd * wdot_d);
}

Eigen::Vector3d euler_pd_torque(const AttitudeGains& gains, const Eigen::Matrix3d& R, const Eigen::Vector3d& w_B,
                                const Eigen::Matrix3d& R_d, const Eigen::Vector3d& w_d) {
  const Eigen::Vector3d eul = euler_zyx(R);
  const Eigen::Vector3d eul_d = euler_zyx(R_d);
  Eigen::Vector3d err;
  for (int i = 0; i < 3; ++i) err[i] = wrap_pi(eul_d[i] - eul[i]);
  return gains.k_R.cwiseProduct(err) - gains.k_w.cwiseProduct(w_B - w_d);
}

}  // namespace dronesim::ctrl
