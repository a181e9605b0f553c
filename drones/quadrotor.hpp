// One quadrotor as a Bullet rigid body, with its rotors and motors.
// Each physics step: motors follow their commands (saturated at [w_min, w_max]) with a first-order
// lag, solved exactly: w(t) = w_c + (w_0 - w_c) e^(-t/tau). The forces of the step use the step's
// mean speed w_bar = w_c + (w_0 - w_c) (tau/dt)(1 - e^(-dt/tau)), not the end-of-step one (which
// would lead the motor by a step). Then every rotor's thrust T_i = k_ge,i c_f w_bar_i|w_bar_i| is
// applied along body z at that rotor's position, with the ground-effect gain (Cheeseman-Bennett)
// k_ge = 1 / (1 - (R / 4h)^2) at rotor height h, h clamped to >= R/2 (k_ge <= 4/3); the reaction
// torque sum s_i c_d w_bar_i|w_bar_i| about body z; drag F_B = -(D_lin + D_rot sum|w_bar_i|) R^T (v - v_wind);
// and, with rotor inertia J_r, the torques of the spinning rotors. A rotor whose reaction torque on
// the body has sign s_i spins about -s_i e_z (angular momentum h_i = -s_i J_r w_i e_z), so Euler's
// equation with internal rotors, J w_dot + w x (J w + sum h_i) + sum h_i_dot = tau, puts on the body
//   spin-up reaction   + J_r (sum s_i w_dot_i) e_z
//   gyroscopic         + J_r (w_B x e_z) (sum s_i w_bar_i)   (w_B at mid-step, extrapolated)
// (with s_i the rotor's spin direction instead, both read with a minus sign).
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

  /// What state() reads, copied out: the conversion (a matrix to a quaternion, a rotation) can
  /// then run later or on another thread (telemetry) and gives the same numbers.
  struct StateSample {
    btTransform T;
    btVector3 v_W, w_W;
    Eigen::Quaterniond q_ref;
  };
  StateSample sample() const { return {body_->getWorldTransform(), body_->getLinearVelocity(), body_->getAngularVelocity(), q_ref_}; }
  static ctrl::State state_of(const StateSample& x);
  /// True state from the body's own transform (no motion-state interpolation). The quaternion
  /// is kept on the hemisphere of the last settled one (no sign jumps from row to row).
  ctrl::State state() const { return state_of(sample()); }
  /// state().p_W, without converting the attitude.
  Eigen::Vector3d position() const { return to_eigen(body_->getWorldTransform().getOrigin()); }
  /// Between Bullet's steps, on the ticks the controller reads the state and often enough that
  /// the body never turns half a turn from it: the current attitude becomes the reference
  /// hemisphere for state(). (Not in state() itself, which drawing may call at any time.)
  void settle_attitude_sign();
  /// state() right after settle_attitude_sign(), before the body moves again: the same numbers,
  /// without converting the attitude a second time.
  ctrl::State settled_state() const;
  /// Thrust gain near the ground at z = 0 (set by the world: its ground and the model's option).
  void set_ground_effect(bool on) { ground_effect_ = on && model_->prop_radius > 0.0; }
  /// The Cheeseman-Bennett gain at rotor height h above the ground, clamped (see above).
  static double ground_effect_gain(double prop_radius, double height);

  void set_rotor_commands(const Eigen::Vector4d& w_cmd) { w_cmd_ = w_cmd; }
  /// A rotor fault: rotor i (0-3) keeps `thrust_factor` in [0, 1] of its thrust and reaction
  /// torque (a damaged or lost propeller), and, with stuck_speed >= 0, turns at that speed
  /// whatever it is commanded (a stuck motor, through the motor's own lag).
  void set_rotor_fault(int i, double thrust_factor, double stuck_speed = -1.0) {
    thrust_factor_[i] = thrust_factor;
    stuck_[i] = stuck_speed;
  }
  const Eigen::Vector4d& thrust_factors() const { return thrust_factor_; }
  const Eigen::Vector4d& rotor_commands() const { return w_cmd_; }
  const Eigen::Vector4d& rotor_speeds() const { return w_; }
  /// Mean rotor speeds over the last motor step, rad/s: what the forces of the step use.
  const Eigen::Vector4d& mean_rotor_speeds() const { return w_mean_; }
  /// Sets the rotor speeds directly (tests, resets).
  void set_rotor_speeds(const Eigen::Vector4d& w) {
    w_ = w_cmd_ = w_mean_ = w;
    w_dot_.setZero();
  }

  /// Back to `init` in place (a reset without rebuilding the body): pose, velocities, motors at
  /// init.rotor_speed (< 0: hover), propeller angles, faults cleared, forces cleared.
  void reset(const InitialState& init);
  /// The parameters the body flies with from now on (domain randomisation: mass, inertia,
  /// thrust and torque constants, drag, motor lag), while its controller and mixer keep the
  /// nominal model's. `plant` must outlive the drone or the next set_plant.
  void set_plant(const QuadrotorModel& plant);
  /// Advances the motors by one physics step.
  void update_motors();
  /// Puts this step's rotor, drag and external forces on the body (call once per step).
  void apply_forces(const Eigen::Vector3d& wind_W, const Eigen::Vector3d& external_force_W);

  /// Propeller angles about body z, rad (unwrapped), for rendering: each turns against its
  /// reaction torque, angle_i += -s_i w_i dt.
  const Eigen::Vector4d& rotor_angles() const { return angles_; }

 private:
  void set_motor_lag();  ///< motor_alpha_ and motor_mean_ from the model's tau

  const QuadrotorModel* model_;                              ///< parameters (owned by the scene)
  const Mixer* mixer_;                                       ///< allocation for this airframe (shared)
  std::unique_ptr<btRigidBody> body_;                        ///< the rigid body
  Eigen::Vector4d w_ = Eigen::Vector4d::Zero();              ///< rotor speeds, rad/s
  Eigen::Vector4d w_cmd_ = Eigen::Vector4d::Zero();          ///< commanded rotor speeds, rad/s
  Eigen::Vector4d thrust_factor_ = Eigen::Vector4d::Ones();  ///< per rotor, faults
  Eigen::Vector4d stuck_ = Eigen::Vector4d::Constant(-1.0);  ///< stuck speed per rotor (-1: none)
  Eigen::Vector4d w_mean_ = Eigen::Vector4d::Zero();         ///< mean speeds over the last step, rad/s
  Eigen::Vector4d w_dot_ = Eigen::Vector4d::Zero();          ///< (w_end - w_start) / dt over the last step, rad/s^2
  double motor_alpha_ = 1.0;                                 ///< 1 - exp(-dt/tau)
  double motor_mean_ = 0.0;                                  ///< (tau/dt)(1 - exp(-dt/tau)): weight of w_0 - w_c in the mean
  bool ground_effect_ = false;
  Eigen::Quaterniond q_ref_ = Eigen::Quaterniond::Identity();  ///< hemisphere reference for state()
  double dt_ = 0.0;                                            ///< physics step, s
  Eigen::Vector4d angles_ = Eigen::Vector4d::Zero();           ///< propeller angles, rad
  btVector3 last_w_B_{0.0, 0.0, 0.0};                          ///< body rate at the last step's start (gyroscopic term)
  bool has_last_w_B_ = false;                                  ///< last_w_B_ is valid
};

}  // namespace dronesim
