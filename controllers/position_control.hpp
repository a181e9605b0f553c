// Outer loop: position PID -> ideal force -> desired attitude and collective thrust.
//
//   f_W   = -Kp e_p - Ki int(e_p) - Kd e_v + m g e3 + m a_d      (per-axis gains, e_p = p - p_d)
//   f_W  <- vertical priority: f_z kept, |f_h| cut to f_z tan(tilt_limit) (and the thrust limit)
//   b3_d  = f_W / |f_W|   (vertical part at least 0.1 m g; within the tilt limit)
//   b1_c  = (cos psi_d, sin psi_d, 0);  b2_d = b3_d x b1_c / |.|;  b1_d = b2_d x b3_d
//   R_d   = [b1_d b2_d b3_d];  thrust = f_W . (R e3), or f_z / (R e3)_z where that holds altitude (thrust_for)
// Reference: Lee, Leok, McClamroch 2010, eq. (12)-(15); the lesson's cascaded controller.
#pragma once

#include <array>
#include <limits>

#include "controllers/pid.hpp"
#include "controllers/types.hpp"

namespace dronesim::ctrl {

struct PositionGains {
  Eigen::Vector3d kp{6.0, 6.0, 8.0};  ///< N/m per axis (x, y, z world)
  Eigen::Vector3d ki{1.0, 1.0, 2.0};  ///< N/(m*s)
  Eigen::Vector3d kd{4.0, 4.0, 5.0};  ///< N/(m/s)
  double i_limit = 5.0;               ///< |integral force| bound per axis, N
  /// The integrators see the position error shortened to this length, m (axis i its share
  /// i_zone |e_i| / |e|; an error along one axis is clamped to +-i_zone): see Pid's i_zone.
  double i_zone = std::numeric_limits<double>::infinity();
  double tilt_limit = 0.6;    ///< max angle between b3_d and e3, rad
  double d_filter_tau = 0.0;  ///< velocity-error low-pass time constant, s
  bool anti_windup = true;    ///< conditional integration (off only for the windup lesson)
  /// The position error fed to the PID is capped at this length (m; infinite: no cap), as PX4's
  /// MPC_XY_ERR_MAX: far from the setpoint the drone flies at the speed K_p e_max / K_d instead of
  /// saturating its rotors and climbing faster than gravity can brake.
  double max_position_error = std::numeric_limits<double>::infinity();
  /// Braking deceleration the approach is planned for, m/s^2 (infinite: none). Far from the
  /// setpoint the position error is shortened so that the speed the PD settles to, K_p/K_d times
  /// the error, is one the drone can still brake at this deceleration over the remaining distance:
  /// sqrt(2 a (d - a / 2k^2)) beyond d = a / k^2, with k = K_p/K_d along the error (ArduPilot's
  /// sqrt controller).
  /// A climb is then braked with thrust left (at a = g/2, half the weight), not with the rotors
  /// idle and the attitude authority gone.
  double brake_accel = std::numeric_limits<double>::infinity();
  /// Feed the desired body rate w_d = d/dt R_d (finite difference over an outer step) to the
  /// attitude loop, as Lee 2010 does; off: only the yaw-rate setpoint is fed forward.
  bool rate_feedforward = false;
};

struct AttitudeTarget {
  Eigen::Matrix3d R_d = Eigen::Matrix3d::Identity();  ///< desired attitude R_WB_d
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();      ///< force to produce, N, world frame (after the limits)
  bool horizontal_limited = false;                    ///< the tilt or thrust limit cut the horizontal force
  bool vertical_limited = false;                      ///< even the vertical force asked for exceeds the thrust limit
  Eigen::Vector3d w_d = Eigen::Vector3d::Zero();      ///< desired body rate (yaw-rate feed-forward), rad/s
};

class PositionController {
 public:
  PositionController() = default;
  PositionController(const VehicleParams& vehicle, const PositionGains& gains);

  void set_gains(const PositionGains& gains);
  const PositionGains& gains() const { return gains_; }

  /// One outer-loop step of length dt. saturated: the mixer clipped the last command.
  AttitudeTarget update(const State& x, const Setpoint& sp, double dt, bool saturated);

  /// Collective thrust for the current attitude R_WB, within [0, max_thrust]: Lee's projection
  /// f_W . (R e3), moved towards f_z / (R e3)_z (the vertical force asked for, whatever the tilt)
  /// where that adds no more horizontal force than asked for (see the .cpp).
  double thrust_for(const Eigen::Vector3d& f_W, const Eigen::Matrix3d& R_WB) const;
  /// b3_z from which vertical priority applies in full (60 deg of tilt); it fades out below.
  static constexpr double kFullPriorityCos = 0.5;

  void reset();
  Eigen::Vector3d integral() const;  ///< the three I terms, N
  void set_integral(const Eigen::Vector3d& i);

 private:
  void apply_limits();
  /// The error length (m) whose PD speed can still be braked at gains_.brake_accel over the
  /// error's length `distance` (= |error|); `distance` itself when there is no plan.
  double brake_limited_error(const Eigen::Vector3d& error, double distance) const;

  VehicleParams vehicle_;            ///< mass, gravity, thrust limit
  PositionGains gains_;              ///< per-axis gains and limits
  std::array<Pid, 3> axis_{};        ///< x, y, z force PIDs (output: force correction, N)
  bool horizontal_limited_ = false;  ///< the last step's horizontal force was cut (anti-windup for x, y)
};

/// The force after vertical priority (PX4's thrust-vector limiting): see limit_thrust_vector.
struct ThrustLimit {
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  ///< limited force, N
  bool horizontal_limited = false;                ///< the horizontal part was shortened
  bool vertical_limited = false;                  ///< the vertical part alone exceeds max_thrust
};

/// Vertical priority under the tilt limit. With the tilt capped at theta_max, projecting the
/// whole demand on the capped axis b3 would give f = f_W . b3, whose vertical part exceeds the
/// z loop's f_z when the horizontal demand is large: the drone climbs on far moves. Instead the
/// vertical part is kept, f_z' = max(f_z, min_vertical), and the horizontal part shortened to
///   |f_h| <= min(f_z' tan(theta_max), sqrt(f_max^2 - f_z'^2)),
/// so that the force lies inside the tilt cone and its magnitude f_z' / cos(theta) within the
/// rotors' range. The thrust along the capped axis is then f_z' / cos(theta_max) at most. When
/// f_z alone exceeds the range, a horizontal margin (kHorizontalMargin of max_thrust, or the
/// horizontal demand if less) is kept and f_z is cut to sqrt(f_max^2 - margin^2).
/// Share of max_thrust kept for the horizontal force when the vertical demand would take it all.
inline constexpr double kHorizontalMargin = 0.5;

ThrustLimit limit_thrust_vector(const Eigen::Vector3d& f_W, double tilt_limit, double max_thrust, double min_vertical);

/// Desired attitude from a force direction and heading, with the tilt limit applied; the force's
/// vertical part is taken as at least min_vertical (N) for the direction.
Eigen::Matrix3d attitude_from_force(const Eigen::Vector3d& f_W, double yaw, double tilt_limit, double min_vertical = 0.0);

}  // namespace dronesim::ctrl
