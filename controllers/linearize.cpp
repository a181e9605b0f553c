#include "controllers/linearize.hpp"

#include <cmath>

#include "controllers/so3.hpp"

namespace dronesim::ctrl {
namespace {

/// Inverse of the right Jacobian of SO(3): phi_dot = Jr^-1(phi) w.
Eigen::Matrix3d right_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d H = hat(phi);
  if (th < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * H + (1.0 / 12.0) * H * H;
  const double c = 1.0 / (th * th) - (1.0 + std::cos(th)) / (2.0 * th * std::sin(th));
  return Eigen::Matrix3d::Identity() + 0.5 * H + c * H * H;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  if (th < 1e-12) return Eigen::Matrix3d::Identity() + hat(phi);
  return Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
}

}  // namespace

Vector12 quad_dynamics(const Vector12& x, const Eigen::Vector4d& u, const VehicleParams& veh) {
  const Eigen::Vector3d v = x.segment<3>(3), phi = x.segment<3>(6), w = x.segment<3>(9);
  const Eigen::Matrix3d R = exp_so3(phi);
  const Eigen::Vector3d drag_W = R * veh.drag.cwiseProduct(R.transpose() * v);
  Vector12 xd;
  xd.segment<3>(0) = v;
  xd.segment<3>(3) = -veh.gravity * Eigen::Vector3d::UnitZ() + (R.col(2) * u[0] - drag_W) / veh.mass;
  xd.segment<3>(6) = right_jacobian_inverse(phi) * w;
  xd.segment<3>(9) = veh.J.ldlt().solve(u.tail<3>() - w.cross(veh.J * w));
  return xd;
}

Linearization hover_linearization(const VehicleParams& veh) {
  Linearization lin;
  const double g = veh.gravity, m = veh.mass;
  lin.u0 << m * g, 0, 0, 0;
  lin.A.block<3, 3>(0, 3).setIdentity();
  // d(R e3 f/m)/d phi at R = I, f = m g: (phi x e3) g = (g phi_y, -g phi_x, 0).
  lin.A(3, 7) = g;
  lin.A(4, 6) = -g;
  lin.A.block<3, 3>(3, 3) = -Eigen::Matrix3d(veh.drag.asDiagonal()) / m;
  lin.A.block<3, 3>(6, 9).setIdentity();
  lin.B(5, 0) = 1.0 / m;
  lin.B.block<3, 3>(9, 1) = veh.J.inverse();
  return lin;
}

Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& F, const Eigen::VectorXd& x) {
  const Eigen::VectorXd f0 = F(x);
  Eigen::MatrixXd Jac(f0.size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x[j]));
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    Jac.col(j) = (F(xp) - F(xm)) / (2.0 * h);
  }
  return Jac;
}

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Vector12 hover_error_state(const State& x, const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref, double yaw_ref) {
  const Eigen::Matrix3d R_psi = Eigen::AngleAxisd(yaw_ref, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Vector12 e;
  e.segment<3>(0) = R_psi.transpose() * (x.p_W - p_ref);
  e.segment<3>(3) = R_psi.transpose() * (x.v_W - v_ref);
  e.segment<3>(6) = rotation_vector(R_psi.transpose() * x.q_WB.toRotationMatrix());
  e.segment<3>(9) = x.w_B;
  return e;
}

}  // namespace dronesim::ctrl
