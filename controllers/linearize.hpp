// Quadrotor rigid-body dynamics as a state-space model, and its linearisation at hover.
//
// State x (12) = [p_W (3), v_W (3), phi (3), w_B (3)] with R_WB = Exp(phi) (rotation vector);
// input u (4) = [f (N, along body z), tau_B (N*m)]. With drag D (body axes, N/(m/s)):
//   p_dot   = v
//   v_dot   = -g e3 + R e3 f / m - R D R^T v / m
//   phi_dot = Jr^-1(phi) w          (Jr: right Jacobian of SO(3))
//   w_dot   = J^-1 (tau - w x J w)
// At hover (x = 0, u = [m g, 0, 0, 0]) this gives A with v_dot_x = g phi_y, v_dot_y = -g phi_x.
// The motor lag is left out (the inputs are the wrench itself): stated wherever A, B are shown.
#pragma once

#include <functional>

#include "controllers/types.hpp"

namespace dronesim::ctrl {

using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Matrix12x4 = Eigen::Matrix<double, 12, 4>;

/// x_dot = f(x, u) of the model above.
Vector12 quad_dynamics(const Vector12& x, const Eigen::Vector4d& u, const VehicleParams& vehicle);

struct Linearization {
  Matrix12 A = Matrix12::Zero();
  Matrix12x4 B = Matrix12x4::Zero();
  Eigen::Vector4d u0 = Eigen::Vector4d::Zero();  ///< hover input [m g, 0, 0, 0]
};

/// Exact Jacobians at hover, written out.
Linearization hover_linearization(const VehicleParams& vehicle);

/// Central-difference Jacobian of F at x (columns: d F / d x_j).
Eigen::MatrixXd numerical_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& F, const Eigen::VectorXd& x);

/// Rotation vector (log map) of a rotation matrix.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R);

/// State vector of a rigid-body state relative to a hover point at p_ref with heading yaw_ref:
/// position, velocity and attitude are expressed in the heading frame so that one hover
/// linearisation serves any yaw.
Vector12 hover_error_state(const State& x, const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ref, double yaw_ref);

}  // namespace dronesim::ctrl
