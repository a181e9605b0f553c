// One quadrotor as a Bullet rigid body, with its rotors and motors.
// Each physics step: motors follow their commands with a first-order lag (exact discretisation
// w += (1 - exp(-dt/tau)) (w_cmd - w)) and saturate at [w_min, w_max]; then every rotor's thrust
// T_i = c_f w_i|w_i| is applied along body z at that rotor's position, the reaction torque
// sum s_i c_d w_i|w_i| about body z, and drag F_B = -(D_lin + D_rot sum|w_i|) (R^T (v - v_wind)).
// Mass and inertia come from the model, not from the collision box.
#pragma once

#include <memory>

#include <btBulletDynamicsCommon.h>

#include "controllers/types.hpp"
#include "drones/model.hpp"

namespace dronesim {

inline btVector3 to_bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d to_eigen(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline btQuaternion to_bt(const Eigen::Quaterniond& q) { return {q.x(), q.y(), q.z(), q.w()}; }
inline Eigen::Quaterniond to_eigen(const btQuaternion& q) { return {q.w(), q.x(), q.y(), q.z()}; }

struct InitialState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< m/s
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();             ///< rad/s
  double rotor_speed = -1.0;  ///< initial rotor speed, rad/s (< 0: hover speed at g = 9.81; World uses its own g)
};

/// What every drone of one model shares: its collision box (with a margin small enough for a
/// Crazyflie-sized box) and its mixer. One per model, not per drone: fewer cache lines per step.
struct Airframe {
  explicit Airframe(const QuadrotorModel& model);
  std::unique_ptr<btBoxShape> shape;
  Mixer mixer;
};

class Quadrotor {
 public:
  /// `airframe` (built from the same model) must outlive the drone.
  Quadrotor(const QuadrotorModel& model, const Airframe& airframe, const InitialState& init, double physics_dt);
  Quadrotor(const Quadrotor&) = delete;
  Quadrotor& operator=(const Quadrotor&) = delete;

  const QuadrotorModel& model() const { return *model_; }
  const Mixer& mixer() const { return *mixer_; }
  btRigidBody& body() { return *body_; }
  const btRigidBody& body() const { return *body_; }

  /// True state from the body's own transform (no motion-state interpolation).
  ctrl::State state() const;

  void set_rotor_commands(const Eigen::Vector4d& w_cmd) { w_cmd_ = w_cmd; }
  const Eigen::Vector4d& rotor_commands() const { return w_cmd_; }
  const Eigen::Vector4d& rotor_speeds() const { return w_; }
  /// Sets the rotor speeds directly (tests, resets).
  void set_rotor_speeds(const Eigen::Vector4d& w) { w_ = w_cmd_ = w; }

  /// Advances the motors by one physics step.
  void update_motors();
  /// Puts this step's rotor, drag and external forces on the body (call once per step).
  void apply_forces(const Eigen::Vector3d& wind_W, const Eigen::Vector3d& external_force_W);

  /// Propeller angles about body z, rad (unwrapped), for rendering: each turns against its
  /// reaction torque, angle_i += -s_i w_i dt.
  const Eigen::Vector4d& rotor_angles() const { return angles_; }

 private:
  const QuadrotorModel* model_;                   ///< parameters (owned by the scene)
  const Mixer* mixer_;                            ///< allocation for this airframe (shared)
  std::unique_ptr<btRigidBody> body_;             ///< the rigid body
  Eigen::Vector4d w_ = Eigen::Vector4d::Zero();   ///< rotor speeds, rad/s
  Eigen::Vector4d w_cmd_ = Eigen::Vector4d::Zero();  ///< commanded rotor speeds, rad/s
  double motor_alpha_ = 1.0;                      ///< 1 - exp(-dt/tau)
  double dt_ = 0.0;                               ///< physics step, s
  Eigen::Vector4d angles_ = Eigen::Vector4d::Zero();  ///< propeller angles, rad
};

}  // namespace dronesim
