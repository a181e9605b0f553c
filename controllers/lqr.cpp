#include "controllers/lqr.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "controllers/flatness.hpp"

namespace dronesim::ctrl {

LqrDesign design_hover_lqr(const VehicleParams& vehicle, const LqrSettings& settings) {
  LqrDesign d;
  d.plant = hover_linearization(vehicle);
  d.motor_states = vehicle.motor_tau > 0.0;
  const int n = d.motor_states ? 16 : 12;
  d.A = Eigen::MatrixXd::Zero(n, n);
  d.B = Eigen::MatrixXd::Zero(n, 4);
  d.Q = Eigen::MatrixXd::Zero(n, n);
  d.A.topLeftCorner(12, 12) = d.plant.A;
  d.Q.topLeftCorner(12, 12) = settings.q.asDiagonal();
  d.R = settings.r.asDiagonal();
  if (d.motor_states) {
    d.A.block(0, 12, 12, 4) = d.plant.B;
    d.A.bottomRightCorner(4, 4) = -Eigen::Matrix4d::Identity() / vehicle.motor_tau;
    d.B.bottomRows(4) = Eigen::Matrix4d::Identity() / vehicle.motor_tau;
  } else {
    d.B.topRows(12) = d.plant.B;
  }
  d.care = solve_care(d.A, d.B, d.Q, d.R);
  if (d.care.ok) d.K = settings.gain_scale * d.care.K;
  return d;
}

LqrController::LqrController(const ControllerConfig& config, const VehicleParams& vehicle, std::shared_ptr<const LqrDesign> design)
    : Controller(config, vehicle) {
  install(config, design ? *design : design_hover_lqr(vehicle_, config.lqr));
}

void LqrController::set_config(const ControllerConfig& config) { install(config, design_hover_lqr(vehicle_, config.lqr)); }

void LqrController::install(const ControllerConfig& config, LqrDesign d) {
  if (!d.care.ok) {
    throw std::invalid_argument("LQR: no stabilizing Riccati solution for these weights (relative residual " +
                                std::to_string(d.care.relative_residual) + "); is every mode penalised?");
  }
  config_ = config;
  design_ = std::move(d);
  lag_alpha_ = vehicle_.motor_tau > 0.0 ? 1.0 - std::exp(-1.0 / (config_.rate_hz * vehicle_.motor_tau)) : 1.0;
}

void LqrController::reset() {
  diag_ = ControllerDiagnostics{};
  saturated_ = false;
  wrench_.setZero();
}

Wrench LqrController::update(const State& x, const Setpoint& sp) {
  // The hover linearisation holds near hover: a far setpoint is approached through a reference
  // at most kMaxPositionError away along the error (as max_position_error does for the cascaded
  // loop), so the drone cruises at the speed the gains settle to instead of tilting past 90 deg
  // (a 4 m step used to flip a seed_quad or a Crazyflie into the ground).
  Eigen::Vector3d p_ref = sp.p_W;
  const Eigen::Vector3d error = sp.p_W - x.p_W;
  if (error.norm() > kMaxPositionError) p_ref = x.p_W + error * (kMaxPositionError / error.norm());
  Vector12 e = hover_error_state(x, p_ref, sp.v_W, sp.yaw);
  // Feed-forward of a trajectory, in the hover linearisation (yaw frame; controllers/flatness.hpp):
  // the error is taken from the reference state of its acceleration and jerk, and the thrust
  // m a_z added.
  const Eigen::Matrix3d R_psi = Eigen::AngleAxisd(sp.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d a = R_psi.transpose() * sp.a_W, jerk = R_psi.transpose() * sp.j_W;
  e.segment<3>(6) -= hover_tilt(a, vehicle_.gravity);
  e.segment<3>(9) -= hover_rates(jerk, sp.yaw_rate, vehicle_.gravity);
  Eigen::Vector4d u = -design_.K.leftCols(12) * e;
  u[0] += vehicle_.mass * a.z();
  if (design_.motor_states) u -= design_.K.rightCols(4) * wrench_;
  const double dt = 1.0 / config_.rate_hz;
  diag_.state_cost += e.dot(design_.Q.topLeftCorner(12, 12) * e) * dt;
  diag_.control_cost += u.dot(design_.R * u) * dt;
  diag_.R_d = Eigen::AngleAxisd(sp.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();

  Wrench w;
  // The design's thrust input is the vertical force at hover; tilted, the same vertical force
  // needs 1 / b3_z of it (vertical priority, as for the cascaded loop), up to 60 deg of tilt.
  const double b3_z = x.q_WB.toRotationMatrix()(2, 2);
  w.thrust = std::clamp((design_.plant.u0[0] + u[0]) / std::max(b3_z, 0.5), 0.0, vehicle_.max_thrust);
  w.torque_B = u.tail<3>();
  // The motors will produce this command after their lag: predict it for the next step.
  const Eigen::Vector4d sent(w.thrust - design_.plant.u0[0], w.torque_B.x(), w.torque_B.y(), w.torque_B.z());
  wrench_ += lag_alpha_ * (sent - wrench_);
  return w;
}

}  // namespace dronesim::ctrl
