#include "controllers/controller.hpp"

#include <cmath>
#include <cstdio>

#include "controllers/lqr.hpp"
#include "controllers/so3.hpp"

namespace dronesim::ctrl {

bool parse_controller_type(std::string_view name, ControllerType& out) {
  if (name == "open_loop") out = ControllerType::open_loop;
  else if (name == "cascaded") out = ControllerType::cascaded;
  else if (name == "lqr") out = ControllerType::lqr;
  else if (name == "external") out = ControllerType::external;
  else return false;
  return true;
}

bool parse_external_input(std::string_view name, ExternalInput& out) {
  if (name == "rotors") out = ExternalInput::rotors;
  else if (name == "wrench") out = ExternalInput::wrench;
  else if (name == "ctbr") out = ExternalInput::ctbr;
  else return false;
  return true;
}

const char* to_string(ExternalInput input) {
  switch (input) {
    case ExternalInput::rotors:
      return "rotors";
    case ExternalInput::wrench:
      return "wrench";
    case ExternalInput::ctbr:
      return "ctbr";
  }
  return "?";
}

bool parse_attitude_law(std::string_view name, AttitudeLaw& out) {
  if (name == "geometric") out = AttitudeLaw::geometric;
  else if (name == "euler") out = AttitudeLaw::euler;
  else return false;
  return true;
}

const char* to_string(ControllerType type) {
  switch (type) {
    case ControllerType::open_loop:
      return "open_loop";
    case ControllerType::cascaded:
      return "cascaded";
    case ControllerType::lqr:
      return "lqr";
    case ControllerType::external:
      return "external";
  }
  return "?";
}

double ControllerDiagnostics::attitude_error(const Eigen::Quaterniond& q_WB) const { return rotation_angle(q_WB.toRotationMatrix(), R_d); }

void ExternalController::reset() { given_ = false; }

Wrench ExternalController::update(const State& x, const Setpoint& /*sp*/) {
  const Wrench hover{vehicle_.mass * vehicle_.gravity, Eigen::Vector3d::Zero()};
  if (!given_) return hover;
  switch (config_.input) {
    case ExternalInput::rotors:
      return hover;  // the world applies the rotor speeds; this is only logged
    case ExternalInput::wrench:
      return Wrench{command_[0], command_.tail<3>()};
    case ExternalInput::ctbr:
      break;
  }
  // Body-rate loop: tau = J K_w (w_d - w) + w x (J w) (the gyroscopic term cancelled).
  const Eigen::Vector3d& w = x.w_B;
  const Eigen::Vector3d w_d = command_.tail<3>();
  const Eigen::Vector3d tau = vehicle_.J * config_.rate_gain.cwiseProduct(w_d - w) + w.cross(vehicle_.J * w);
  return Wrench{command_[0], tau};
}

Wrench OpenLoopController::update(const State& /*x*/, const Setpoint& /*sp*/) {
  return Wrench{vehicle_.mass * vehicle_.gravity, Eigen::Vector3d::Zero()};
}

CascadedController::CascadedController(const ControllerConfig& config, const VehicleParams& vehicle)
    : Controller(config, vehicle), position_(vehicle, config.position) {
  set_config(config);
}

void CascadedController::set_config(const ControllerConfig& config) {
  config_ = config;
  position_.set_gains(config.position);
  outer_every_ = std::max(1, static_cast<int>(std::lround(config.rate_hz / config.position_rate_hz)));
}

void CascadedController::reset() {
  position_.reset();
  inner_steps_ = 0;
  target_ = AttitudeTarget{};
  saturated_ = false;
}

Wrench CascadedController::update(const State& x, const Setpoint& sp) {
  const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
  if (inner_steps_ % outer_every_ == 0) {
    const double dt_outer = outer_every_ / config_.rate_hz;
    const Eigen::Matrix3d R_d_prev = target_.R_d;
    target_ = position_.update(x, sp, dt_outer, saturated_);
    // Desired body rate from the change of R_d over one outer step: w_d = log(R_d,prev^T R_d)^vee / dt
    // (small-angle form). Lee 2010 feeds w_d forward; without it the attitude loop lags the
    // position loop's turning target, which is what limits aggressive position gains.
    diag_.R_d = target_.R_d;
    diag_.integral = position_.integral();
    diag_.thrust_limited = target_.vertical_limited;
    if (config_.position.rate_feedforward && inner_steps_ > 0)
      target_.w_d = vee(R_d_prev.transpose() * target_.R_d - target_.R_d.transpose() * R_d_prev) / (2.0 * dt_outer);
  }
  ++inner_steps_;

  Wrench out;
  out.thrust = position_.thrust_for(target_.f_W, R);
  if (config_.attitude == AttitudeLaw::geometric) {
    out.torque_B = geometric_torque(config_.attitude_gains, vehicle_.J, R, x.w_B, target_.R_d, target_.w_d, Eigen::Vector3d::Zero());
  } else {
    out.torque_B = euler_pd_torque(config_.attitude_gains, R, x.w_B, target_.R_d, target_.w_d);
  }
  return out;
}

bool divides_rate(double rate, double base_hz) {
  const double ratio = base_hz / rate;
  return std::isfinite(ratio) && ratio > 1.0 - 1e-9 && std::abs(ratio - std::round(ratio)) < 1e-9;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string validate(const ControllerConfig& c) {
  const auto finite = [](const auto& m) { return m.allFinite(); };
  const PositionGains& p = c.position;
  const AttitudeGains& a = c.attitude_gains;
  if (!(std::isfinite(c.rate_hz) && c.rate_hz > 0.0)) return "rate_hz must be a positive number";
  if (!(std::isfinite(c.position_rate_hz) && c.position_rate_hz > 0.0)) return "position_rate_hz must be a positive number";
  if (!divides_rate(c.position_rate_hz, c.rate_hz)) return "position_rate_hz must divide rate_hz evenly";
  const struct {
    const char* name;
    Eigen::Vector3d v;
  } gains[] = {{"kp", p.kp}, {"ki", p.ki}, {"kd", p.kd}, {"k_R", a.k_R}, {"k_w", a.k_w}};
  for (const auto& g : gains) {
    if (!finite(g.v)) return std::string("gains.") + g.name + " must be finite";
    if ((g.v.array() < 0.0).any()) return std::string("gains.") + g.name + " must not be negative";
  }
  if (!(std::isfinite(p.i_limit) && p.i_limit >= 0.0)) return "gains.i_limit must be a non-negative number";
  if (!(p.i_zone > 0.0)) return "gains.i_zone must be positive";
  if (!(p.tilt_limit > 0.0 && p.tilt_limit <= M_PI / 2)) return "gains.tilt_limit must be in (0, pi/2] rad";
  if (!(std::isfinite(p.d_filter_tau) && p.d_filter_tau >= 0.0)) return "gains.d_filter_tau must be a non-negative number";
  if (!(p.max_position_error > 0.0)) return "gains.max_position_error must be positive";
  if (!(p.brake_accel > 0.0)) return "gains.brake_accel must be positive";
  if (!finite(c.lqr.q) || (c.lqr.q.array() < 0.0).any()) return "lqr.q: state weights must be finite and not negative";
  if (!finite(c.lqr.r) || (c.lqr.r.array() <= 0.0).any()) return "lqr.r: input weights must be finite and positive";
  if (!(std::isfinite(c.lqr.gain_scale) && c.lqr.gain_scale > 0.0)) return "lqr.gain_scale must be positive";
  if (!finite(c.rate_gain) || (c.rate_gain.array() < 0.0).any()) return "rate_gain must be finite and not negative";
  return {};
}

std::string validate(const ControllerConfig& c, double physics_hz) {
  if (std::string why = validate(c); !why.empty()) return why;
  if (!divides_rate(c.rate_hz, physics_hz)) {
    return "rate_hz (" + format_number(c.rate_hz) + " Hz) must divide the physics rate (" + format_number(physics_hz) + " Hz) evenly";
  }
  return {};
}

std::unique_ptr<Controller> make_controller(const ControllerConfig& config, const VehicleParams& vehicle,
                                            std::shared_ptr<const LqrDesign> design) {
  switch (config.type) {
    case ControllerType::open_loop:
      return std::make_unique<OpenLoopController>(config, vehicle);
    case ControllerType::cascaded:
      return std::make_unique<CascadedController>(config, vehicle);
    case ControllerType::lqr:
      return std::make_unique<LqrController>(config, vehicle, std::move(design));
    case ControllerType::external:
      return std::make_unique<ExternalController>(config, vehicle);
  }
  return nullptr;
}

}  // namespace dronesim::ctrl
