#include "controllers/position_control.hpp"

#include <algorithm>
#include <cmath>

#include "controllers/flatness.hpp"

namespace dronesim::ctrl {

PositionController::PositionController(const VehicleParams& vehicle, const PositionGains& gains) : vehicle_(vehicle) { set_gains(gains); }

void PositionController::set_gains(const PositionGains& gains) {
  gains_ = gains;
  apply_limits();
}

void PositionController::apply_limits() {
  const double weight = vehicle_.mass * vehicle_.gravity;
  for (int i = 0; i < 3; ++i) {
    axis_[i].set_gains({gains_.kp[i], gains_.ki[i], gains_.kd[i]});
    axis_[i].set_derivative_filter(gains_.d_filter_tau);
    axis_[i].set_anti_windup(gains_.anti_windup);
    PidLimits lim;
    lim.i_limit = gains_.i_limit;
    lim.i_zone = gains_.i_zone;
    if (i == 2) {
      // The rotors cannot pull down, nor push more than their sum: bound the vertical
      // correction to what is reachable so the output clamp (and anti-windup) sees it.
      lim.u_min = -weight;
      lim.u_max = std::isfinite(vehicle_.max_thrust) ? vehicle_.max_thrust - weight : lim.u_max;
    }
    axis_[i].set_limits(lim);
  }
}

AttitudeTarget PositionController::update(const State& x, const Setpoint& sp, double dt, bool saturated) {
  Eigen::Vector3d p_ref = sp.p_W;
  const Eigen::Vector3d error = sp.p_W - x.p_W;
  const double distance = error.norm();
  const double fed = std::min(gains_.max_position_error, brake_limited_error(error, distance));
  if (fed < distance) p_ref = x.p_W + error * (fed / distance);
  // i_zone bounds the length of the error the integrators see, not each axis alone: beyond it,
  // axis i sees its share i_zone |e_i| / |e|. On a far lateral move the altitude integrator then
  // does not learn the few centimetres of transient sag as if they were a steady disturbance
  // (which left a 1 cm tail after a 4 m move); an error along one axis is clamped as before.
  if (std::isfinite(gains_.i_zone)) {
    const Eigen::Vector3d e_fed = p_ref - x.p_W;
    const double n = e_fed.norm();
    for (int i = 0; i < 3; ++i) axis_[i].set_i_zone(n > gains_.i_zone ? gains_.i_zone * std::abs(e_fed[i]) / n : gains_.i_zone);
  }
  Eigen::Vector3d correction;
  for (int i = 0; i < 3; ++i) {
    // The horizontal axes also stop integrating while the last step's tilt limit cut their force
    // (vertical priority below): that clip is their actuator saturation.
    const bool clipped = saturated || (i < 2 && horizontal_limited_);
    correction[i] = axis_[i].update_with_rates(p_ref[i], x.p_W[i], sp.v_W[i], x.v_W[i], dt, clipped);
  }
  AttitudeTarget out;
  out.f_W = correction + vehicle_.mass * (vehicle_.gravity * Eigen::Vector3d::UnitZ() + sp.a_W);
  // Direction only: at least 10 % of the weight stays vertical, so that a demand to brake a climb
  // (f_z <= 0) with a small sideways part gives a small tilt, not one at the limit.
  const double min_vertical = 0.1 * vehicle_.mass * vehicle_.gravity;
  const ThrustLimit limit = limit_thrust_vector(out.f_W, gains_.tilt_limit, vehicle_.max_thrust, min_vertical);
  out.f_W = limit.f_W;
  out.horizontal_limited = limit.horizontal_limited;
  out.vertical_limited = limit.vertical_limited;
  horizontal_limited_ = limit.horizontal_limited;
  out.R_d = attitude_from_force(out.f_W, sp.yaw, gains_.tilt_limit, min_vertical);
  // Body rates that the jerk asks for (differential flatness: controllers/flatness.hpp).
  out.w_d =
      flat_body_rates(out.R_d, out.f_W.dot(out.R_d.col(2)), vehicle_.mass, sp.j_W, sp.yaw_rate, 1e-3 * vehicle_.mass * vehicle_.gravity);
  return out;
}

double PositionController::brake_limited_error(const Eigen::Vector3d& error, double distance) const {
  const double a = gains_.brake_accel;
  if (!std::isfinite(a) || !(distance > 0.0)) return distance;
  // k (1/s): the speed the PD settles to per metre of error along the error's direction u,
  // (u' K_p u) / (u' K_d u); K_p/K_d of an axis when the error lies along it.
  const Eigen::Vector3d u2 = error.cwiseAbs2() / (distance * distance);
  const double kp = gains_.kp.dot(u2), kd = gains_.kd.dot(u2);
  if (!(kp > 0.0 && kd > 0.0)) return distance;
  const double k = kp / kd;
  const double linear = a / (k * k);
  if (distance <= linear) return distance;
  return std::sqrt(2.0 * a * (distance - 0.5 * linear)) / k;  // the error whose speed k e is the brakeable one
}

double PositionController::thrust_for(const Eigen::Vector3d& f_W, const Eigen::Matrix3d& R_WB) const {
  const Eigen::Vector3d b3 = R_WB.col(2);
  const double projected = f_W.dot(b3);
  if (!(b3.z() > 0.0)) return std::clamp(projected, 0.0, vehicle_.max_thrust);
  // Vertical priority also while the attitude catches up with R_d. Lee's projection f_W . b3 has
  // a vertical part (f_W . b3) b3_z that exceeds f_z whenever b3 lies between e3 and b3_d (by the
  // factor cos(theta_d - theta) cos(theta) / cos(theta_d): 10 % at theta = theta_d / 2 for a
  // 0.6 rad limit), so a drone tilting into a far move climbs. The thrust that puts exactly f_z
  // upwards is f_v = f_z / b3_z:
  //  - below the projection, it is taken (less thrust: no climb, and no more sideways force);
  //  - above it (the body tilts more than asked, e.g. rolling through a brake), it is taken only
  //    as far as the horizontal part it brings along stays within the horizontal force asked
  //    for, f_h = |f_h,d|^2 / (f_h,d . b3_h) along f_h,d: a drone righting itself from a flip,
  //    asked for a vertical force, gets the projection, not a sideways shove.
  // The correction fades in with (b3_z / cos 60 deg)^2, so the thrust is continuous through b3_z = 0.
  const double vertical = f_W.z() / b3.z();
  double prioritised = vertical;
  if (vertical > projected) {
    const Eigen::Vector2d f_h = f_W.head<2>(), b3_h = b3.head<2>();
    const double along = f_h.dot(b3_h);
    const double horizontal_cap = along > 0.0 ? f_h.squaredNorm() / along : 0.0;
    prioritised = std::max(projected, std::min(vertical, horizontal_cap));
  }
  const double fade = std::min(1.0, b3.z() * b3.z() / (kFullPriorityCos * kFullPriorityCos));
  return std::clamp(projected + fade * (prioritised - projected), 0.0, vehicle_.max_thrust);
}

void PositionController::reset() {
  for (auto& pid : axis_) pid.reset();
  horizontal_limited_ = false;
}

Eigen::Vector3d PositionController::integral() const { return {axis_[0].integral(), axis_[1].integral(), axis_[2].integral()}; }

void PositionController::set_integral(const Eigen::Vector3d& i) {
  for (int k = 0; k < 3; ++k) axis_[k].set_integral(i[k]);
}

ThrustLimit limit_thrust_vector(const Eigen::Vector3d& f_W, double tilt_limit, double max_thrust, double min_vertical) {
  ThrustLimit out;
  out.f_W = f_W;
  // The vertical part the z loop asks for (at least min_vertical, as the direction takes it) is
  // kept, up to sqrt(f_max^2 - m^2) with m the horizontal margin; the horizontal part gets what
  // the tilt limit and the thrust limit leave of it:
  //   |f_h| <= f_z tan(theta_max)   and   |f_h| <= sqrt(f_max^2 - f_z^2).
  const double h = std::hypot(f_W.x(), f_W.y());
  if (std::isfinite(max_thrust)) {
    // A margin of the thrust stays horizontal when the vertical demand alone would take it all
    // (PX4's MPC_THR_XY_MARG): a drone falling after a flip still corrects its drift.
    const double margin = std::min(h, kHorizontalMargin * max_thrust);
    const double z_max = std::sqrt(max_thrust * max_thrust - margin * margin);
    if (out.f_W.z() > z_max) {
      out.f_W.z() = z_max;
      out.vertical_limited = true;  // the vertical force asked for cannot be given
    }
  }
  const double f_z = std::max(out.f_W.z(), min_vertical);
  double h_max = tilt_limit < 0.5 * M_PI ? f_z * std::tan(tilt_limit) : std::numeric_limits<double>::infinity();
  if (std::isfinite(max_thrust)) h_max = std::min(h_max, std::sqrt(std::max(0.0, max_thrust * max_thrust - f_z * f_z)));
  if (h > h_max) {
    const double scale = h > 0.0 ? h_max / h : 0.0;
    out.f_W.x() *= scale;
    out.f_W.y() *= scale;
    out.horizontal_limited = true;
  }
  return out;
}

Eigen::Matrix3d attitude_from_force(const Eigen::Vector3d& f_W, double yaw, double tilt_limit, double min_vertical) {
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d f = f_W;
  f.z() = std::max(f.z(), min_vertical);
  Eigen::Vector3d b3 = f.norm() > 1e-9 ? Eigen::Vector3d(f.normalized()) : e3;
  const double tilt = std::acos(std::clamp(b3.dot(e3), -1.0, 1.0));
  if (tilt > tilt_limit) {
    // Keep the horizontal direction of the demand, cap its angle from vertical. A demand with no
    // horizontal part beyond the limit points down (brake a climb harder than gravity can): stay
    // level and let the thrust clamp to zero, rather than tip over in an arbitrary direction.
    Eigen::Vector3d horizontal(b3.x(), b3.y(), 0.0);
    const double n = horizontal.norm();
    b3 = n > 1e-9 ? Eigen::Vector3d(std::cos(tilt_limit) * e3 + std::sin(tilt_limit) * horizontal / n) : e3;
  }
  const Eigen::Vector3d b1c(std::cos(yaw), std::sin(yaw), 0.0);
  Eigen::Vector3d b2 = b3.cross(b1c);
  if (b2.norm() < 1e-9) b2 = b3.cross(Eigen::Vector3d::UnitY());
  b2.normalize();
  const Eigen::Vector3d b1 = b2.cross(b3);
  Eigen::Matrix3d R_d;
  R_d << b1, b2, b3;
  return R_d;
}

}  // namespace dronesim::ctrl
