#include "drones/quadrotor.hpp"

#include <algorithm>
#include <cmath>

namespace dronesim {

Airframe::Airframe(const QuadrotorModel& model)
    : shape(std::make_unique<btBoxShape>(to_bt(model.collision_half_extents))), mixer(model.mixer()) {
  // Bullet's default 4 cm margin would swallow a Crazyflie-sized box.
  shape->setMargin(std::min(0.01, 0.25 * model.collision_half_extents.minCoeff()));
}

Quadrotor::Quadrotor(const QuadrotorModel& model, const Airframe& airframe, const InitialState& init, double physics_dt)
    : model_(&model), mixer_(&airframe.mixer), dt_(physics_dt) {
  btRigidBody::btRigidBodyConstructionInfo info(model.mass, nullptr, airframe.shape.get(), to_bt(model.inertia));
  info.m_startWorldTransform = btTransform(to_bt(init.q_WB.normalized()), to_bt(init.p_W));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_friction = 0.6;
  info.m_restitution = 0.0;
  body_ = std::make_unique<btRigidBody>(info);
  body_->setActivationState(DISABLE_DEACTIVATION);
  body_->setLinearVelocity(to_bt(init.v_W));
  body_->setAngularVelocity(to_bt(init.q_WB.normalized() * init.w_B));

  set_motor_lag();
  q_ref_ = init.q_WB.normalized();
  const double w0 = init.rotor_speed < 0.0 ? model.hover_speed() : init.rotor_speed;
  set_rotor_speeds(Eigen::Vector4d::Constant(std::clamp(w0, model.w_min, model.w_max)));
}

void Quadrotor::set_motor_lag() {
  // One exp per drone and model, not per rotor per step.
  const double tau = model_->motor_tau;
  motor_alpha_ = tau > 0.0 ? 1.0 - std::exp(-dt_ / tau) : 1.0;
  motor_mean_ = tau > 0.0 ? tau / dt_ * motor_alpha_ : 0.0;
}

void Quadrotor::reset(const InitialState& init) {
  const Eigen::Quaterniond q = init.q_WB.normalized();
  const btTransform T(to_bt(q), to_bt(init.p_W));
  body_->setWorldTransform(T);
  body_->setInterpolationWorldTransform(T);
  body_->setLinearVelocity(to_bt(init.v_W));
  body_->setAngularVelocity(to_bt(q * init.w_B));
  body_->setInterpolationLinearVelocity(to_bt(init.v_W));
  body_->setInterpolationAngularVelocity(to_bt(q * init.w_B));
  body_->clearForces();
  q_ref_ = q;
  last_w_B_.setZero();
  has_last_w_B_ = false;
  angles_.setZero();
  thrust_factor_.setOnes();
  stuck_.setConstant(-1.0);
  const double w0 = init.rotor_speed < 0.0 ? model_->hover_speed() : init.rotor_speed;
  set_rotor_speeds(Eigen::Vector4d::Constant(std::clamp(w0, model_->w_min, model_->w_max)));
}

void Quadrotor::set_plant(const QuadrotorModel& plant) {
  model_ = &plant;
  body_->setMassProps(plant.mass, to_bt(plant.inertia));
  body_->updateInertiaTensor();
  set_motor_lag();
}

ctrl::State Quadrotor::state_of(const StateSample& x) {
  ctrl::State s;
  s.p_W = to_eigen(x.T.getOrigin());
  s.q_WB = to_eigen(x.T.getRotation());
  if (s.q_WB.dot(x.q_ref) < 0.0) s.q_WB.coeffs() = -s.q_WB.coeffs();
  s.v_W = to_eigen(x.v_W);
  s.w_B = s.q_WB.conjugate() * to_eigen(x.w_W);
  return s;
}

ctrl::State Quadrotor::settled_state() const {
  ctrl::State s;
  s.p_W = to_eigen(body_->getWorldTransform().getOrigin());
  s.q_WB = q_ref_;  // what state() would compute now: settle_attitude_sign() just did
  s.v_W = to_eigen(body_->getLinearVelocity());
  s.w_B = s.q_WB.conjugate() * to_eigen(body_->getAngularVelocity());
  return s;
}

void Quadrotor::settle_attitude_sign() {
  const Eigen::Quaterniond q = to_eigen(body_->getWorldTransform().getRotation());
  q_ref_ = q.dot(q_ref_) < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

double Quadrotor::ground_effect_gain(double prop_radius, double height) {
  const double h = std::max(height, 0.5 * prop_radius);
  const double r = prop_radius / (4.0 * h);
  return 1.0 / (1.0 - r * r);
}

void Quadrotor::update_motors() {
  Eigen::Vector4d target = w_cmd_.cwiseMax(model_->w_min).cwiseMin(model_->w_max);
  for (int i = 0; i < 4; ++i) {
    if (stuck_[i] >= 0.0) target[i] = stuck_[i];
  }
  const Eigen::Vector4d w0 = w_;
  w_ = w0 + motor_alpha_ * (target - w0);
  w_mean_ = target + motor_mean_ * (w0 - target);
  w_dot_ = (w_ - w0) / dt_;
  // The exact integral of the speed over the step.
  angles_ -= model_->spins.cwiseProduct(w_mean_) * dt_;
}

void Quadrotor::apply_forces(const Eigen::Vector3d& wind_W, const Eigen::Vector3d& external_force_W) {
  const btTransform& T = body_->getWorldTransform();
  const btMatrix3x3& R = T.getBasis();
  const btVector3 z_W = R.getColumn(2);
  const btVector3 R_z = R.getRow(2);  // (R r).z = R_z . r: a rotor's height above the body origin
  const QuadrotorModel& m = *model_;

  // Summed in the body frame and put on the body once: the thrusts T_i along body z at r_i give
  // the force (sum T_i) e_z and the torque sum r_i x T_i e_z = (sum r_y,i T_i, -sum r_x,i T_i, 0).
  const double z = T.getOrigin().z();
  const bool ground = ground_effect_ && z_W.z() > 0.0;  // only a rotor blowing down onto the ground gains
  double thrust = 0.0, roll = 0.0, pitch = 0.0, yaw_torque = 0.0;
  double speed_sum = 0.0;
  double spin_sum = 0.0;  // sum s_i w_bar_i, rad/s
  for (int i = 0; i < 4; ++i) {
    const double w = w_mean_[i];
    const double u = thrust_factor_[i] * w * std::abs(w);
    const double rx = m.rotor_positions(0, i), ry = m.rotor_positions(1, i);
    const double gain = ground ? ground_effect_gain(m.prop_radius, z + R_z.dot(btVector3(rx, ry, m.rotor_positions(2, i)))) : 1.0;
    const double t = gain * m.c_f * u;
    thrust += t;
    roll += ry * t;
    pitch -= rx * t;
    yaw_torque += m.spins[i] * m.c_d * u;
    speed_sum += std::abs(w);
    spin_sum += m.spins[i] * w;
  }
  btVector3 torque_W = R * btVector3(roll, pitch, 0.0);
  if (m.rotor_inertia > 0.0) {
    yaw_torque += m.rotor_inertia * m.spins.dot(w_dot_);
    // The gyroscopic torque at the step's middle: the body rate extrapolated half a step from the
    // last two, w_mid = w_k + (w_k - w_{k-1}) / 2 (second order). Evaluated at w_k (explicit
    // Euler), the term carries an error of -(dt/2) J^-1 J_r S (w_dot x e_z) per unit time, which
    // accumulates into a constant body-rate offset once a manoeuvre ends.
    const btVector3 w_B = body_->getAngularVelocity() * R;  // R^T w_W
    const btVector3 w_mid = has_last_w_B_ ? w_B + 0.5 * (w_B - last_w_B_) : w_B;
    last_w_B_ = w_B;
    has_last_w_B_ = true;
    torque_W += R * btVector3(w_mid.y(), -w_mid.x(), 0.0) * (m.rotor_inertia * spin_sum);
  }
  body_->applyTorque(torque_W + z_W * yaw_torque);

  const btVector3 v_rel_B = (body_->getLinearVelocity() - to_bt(wind_W)) * R;  // R^T v
  const Eigen::Vector3d coeff = m.drag_linear + m.drag_rotor * speed_sum;
  const btVector3 drag_B(-coeff.x() * v_rel_B.x(), -coeff.y() * v_rel_B.y(), -coeff.z() * v_rel_B.z());
  body_->applyCentralForce(z_W * thrust + R * drag_B + to_bt(external_force_W));
}

}  // namespace dronesim
