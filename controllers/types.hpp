// Plain data shared by every controller: rigid-body state, setpoint, wrench command.
// Units: SI. Frames: world W is Z-up (ENU), body B is FLU; thrust acts along body +z.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace dronesim::ctrl {

/// True rigid-body state of one vehicle, as the simulator reads it.
struct State {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< position, m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< velocity, m/s
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< attitude, body to world
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();             ///< angular velocity in body frame, rad/s
};

/// Reference from a trajectory: p_d(t), v_d(t), a_d(t), psi_d(t), psi_dot_d(t).
struct Setpoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< desired position, m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< desired velocity, m/s
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< desired acceleration (feed-forward), m/s^2
  Eigen::Vector3d j_W = Eigen::Vector3d::Zero();  ///< desired jerk (feed-forward of body rates), m/s^3
  double yaw = 0.0;                               ///< desired heading psi_d, rad
  double yaw_rate = 0.0;                          ///< desired heading rate, rad/s
};

/// What a controller asks of the mixer: collective thrust along body z and body torque.
struct Wrench {
  double thrust = 0.0;                                 ///< N, along body +z
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  ///< N*m, body frame

  Eigen::Vector4d as_vector() const { return {thrust, torque_B.x(), torque_B.y(), torque_B.z()}; }
};

/// Gravity where nothing says otherwise (a scene's world.gravity does), m/s^2.
inline constexpr double kDefaultGravity = 9.81;

/// The parameters of the vehicle that a controller may use (a subset of the drone model).
struct VehicleParams {
  double mass = 1.0;                                            ///< kg
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity() * 0.01;       ///< inertia about the COM, body frame, kg*m^2
  double gravity = kDefaultGravity;                             ///< m/s^2, acts along -z_W
  double max_thrust = std::numeric_limits<double>::infinity();  ///< N, sum of all rotors at full speed
  Eigen::Vector3d drag = Eigen::Vector3d::Zero();               ///< linear drag at hover, body axes, N/(m/s)
  double motor_tau = 0.0;                                       ///< first-order lag from commanded to produced wrench, s (0: none)
};

}  // namespace dronesim::ctrl
