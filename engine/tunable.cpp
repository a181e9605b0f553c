#include "engine/tunable.hpp"

#include <cmath>
#include <limits>

namespace dronesim {
namespace {

using Scope = FieldSpec::Scope;
using Type = FieldSpec::Type;

FieldSpec number(std::string name, Scope scope, int size, double min, double max, std::string unit, bool min_open = false) {
  FieldSpec f;
  f.name = std::move(name);
  f.scope = scope;
  f.size = size;
  f.min = min;
  f.max = max;
  f.unit = std::move(unit);
  f.min_open = min_open;
  return f;
}

FieldSpec choice(std::string name, std::vector<std::string> choices) {
  FieldSpec f;
  f.name = std::move(name);
  f.type = Type::choice;
  f.size = 0;
  f.choices = std::move(choices);
  return f;
}

FieldSpec toggle(std::string name) {
  FieldSpec f = number(std::move(name), Scope::controller, 1, 0.0, 1.0, "");
  f.type = Type::toggle;
  return f;
}

Eigen::VectorXd as_vector(const FieldValue& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.numbers.data(), static_cast<long>(v.numbers.size()));
}

/// The fields whose default is "none" (infinity) take their top, kTop, to mean none again.
constexpr double kTop = 1000.0;
double none_at_top(double v) { return v >= kTop ? std::numeric_limits<double>::infinity() : v; }

FieldValue numbers(const Eigen::VectorXd& v) { return {std::vector<double>(v.data(), v.data() + v.size()), {}}; }

}  // namespace

const std::vector<FieldSpec>& field_specs() {
  static const std::vector<FieldSpec> specs = {
      choice("type", {"cascaded", "lqr", "open_loop"}),
      choice("attitude", {"geometric", "euler"}),
      number("rate_hz", Scope::controller, 1, 0.0, 10000.0, "Hz", true),
      number("gains.kp", Scope::controller, 3, 0.0, 1000.0, "N/m"),
      number("gains.ki", Scope::controller, 3, 0.0, 1000.0, "N/(m s)"),
      number("gains.kd", Scope::controller, 3, 0.0, 1000.0, "N/(m/s)"),
      number("gains.i_limit", Scope::controller, 1, 0.0, 1000.0, "N"),
      // i_zone and the approach plans: their top, kTop, stands for "none" (infinity).
      number("gains.i_zone", Scope::controller, 1, 0.0, kTop, "m", true),
      number("gains.tilt_limit", Scope::controller, 1, 0.0, M_PI / 2, "rad", true),
      toggle("gains.anti_windup"),
      number("gains.max_position_error", Scope::controller, 1, 0.0, kTop, "m", true),
      number("gains.brake_accel", Scope::controller, 1, 0.0, kTop, "m/s^2", true),
      toggle("gains.rate_feedforward"),
      number("gains.k_R", Scope::controller, 3, 0.0, 100.0, "N m/rad"),
      number("gains.k_w", Scope::controller, 3, 0.0, 100.0, "N m/(rad/s)"),
      number("lqr.q", Scope::controller, 12, 0.0, 1e6, ""),
      number("lqr.r", Scope::controller, 4, 0.0, 1e6, "", true),
      number("target", Scope::drone, 3, -1000.0, 1000.0, "m"),
      number("yaw", Scope::drone, 1, -2 * M_PI, 2 * M_PI, "rad"),
      number("wind.velocity", Scope::world, 3, -50.0, 50.0, "m/s"),
      number("wind.turbulence", Scope::world, 1, 0.0, 20.0, "m/s"),
  };
  return specs;
}

const FieldSpec* find_field(std::string_view name) {
  for (const FieldSpec& f : field_specs()) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string check_value(const FieldSpec& spec, const FieldValue& value) {
  if (spec.type == Type::choice) {
    for (const std::string& c : spec.choices) {
      if (c == value.text) return {};
    }
    std::string list;
    for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
    return "expected one of: " + list;
  }
  if (static_cast<int>(value.numbers.size()) != spec.size) {
    return spec.size == 1 ? "expected one number" : "expected " + std::to_string(spec.size) + " numbers";
  }
  for (double v : value.numbers) {
    if (!std::isfinite(v)) return "must be a finite number";
    if (spec.type == Type::toggle && v != 0.0 && v != 1.0) return "expected true or false";
    if (v < spec.min || (spec.min_open && v == spec.min)) {
      if (spec.min == 0.0) return spec.min_open ? "must be positive" : "must not be negative";
      return "must be at least " + ctrl::format_number(spec.min) + (spec.unit.empty() ? "" : " " + spec.unit);
    }
    if (v > spec.max) return "must be at most " + ctrl::format_number(spec.max) + (spec.unit.empty() ? "" : " " + spec.unit);
  }
  return {};
}

std::string apply_controller_field(ctrl::ControllerConfig& config, std::string_view field, const FieldValue& value) {
  const FieldSpec* spec = find_field(field);
  if (!spec || spec->scope != Scope::controller) return "not a controller field";
  if (std::string why = check_value(*spec, value); !why.empty()) return why;
  ctrl::ControllerConfig c = config;
  const Eigen::VectorXd v = spec->type == Type::choice ? Eigen::VectorXd() : as_vector(value);
  if (field == "type") ctrl::parse_controller_type(value.text, c.type);
  else if (field == "attitude") ctrl::parse_attitude_law(value.text, c.attitude);
  else if (field == "rate_hz") {
    // The outer loop keeps its ratio to the inner one.
    const double ratio = std::round(c.rate_hz / c.position_rate_hz);
    c.rate_hz = v[0];
    c.position_rate_hz = v[0] / ratio;
  } else if (field == "gains.kp") c.position.kp = v;
  else if (field == "gains.ki") c.position.ki = v;
  else if (field == "gains.kd") c.position.kd = v;
  else if (field == "gains.i_limit") c.position.i_limit = v[0];
  else if (field == "gains.i_zone") c.position.i_zone = none_at_top(v[0]);
  else if (field == "gains.tilt_limit") c.position.tilt_limit = v[0];
  else if (field == "gains.anti_windup") c.position.anti_windup = v[0] != 0.0;
  else if (field == "gains.max_position_error") c.position.max_position_error = none_at_top(v[0]);
  else if (field == "gains.brake_accel") c.position.brake_accel = none_at_top(v[0]);
  else if (field == "gains.rate_feedforward") c.position.rate_feedforward = v[0] != 0.0;
  else if (field == "gains.k_R") c.attitude_gains.k_R = v;
  else if (field == "gains.k_w") c.attitude_gains.k_w = v;
  else if (field == "lqr.q") c.lqr.q = v;
  else if (field == "lqr.r") c.lqr.r = v;
  if (std::string why = ctrl::validate(c); !why.empty()) return why;
  config = c;
  return {};
}

FieldValue controller_field(const ctrl::ControllerConfig& c, std::string_view field) {
  if (field == "type") return {{}, ctrl::to_string(c.type)};
  if (field == "attitude") return {{}, c.attitude == ctrl::AttitudeLaw::euler ? "euler" : "geometric"};
  if (field == "rate_hz") return {{c.rate_hz}, {}};
  if (field == "gains.kp") return numbers(c.position.kp);
  if (field == "gains.ki") return numbers(c.position.ki);
  if (field == "gains.kd") return numbers(c.position.kd);
  if (field == "gains.i_limit") return {{c.position.i_limit}, {}};
  if (field == "gains.i_zone") return {{std::min(c.position.i_zone, kTop)}, {}};
  if (field == "gains.tilt_limit") return {{c.position.tilt_limit}, {}};
  if (field == "gains.anti_windup") return {{c.position.anti_windup ? 1.0 : 0.0}, {}};
  if (field == "gains.max_position_error") return {{std::min(c.position.max_position_error, kTop)}, {}};
  if (field == "gains.brake_accel") return {{std::min(c.position.brake_accel, kTop)}, {}};
  if (field == "gains.rate_feedforward") return {{c.position.rate_feedforward ? 1.0 : 0.0}, {}};
  if (field == "gains.k_R") return numbers(c.attitude_gains.k_R);
  if (field == "gains.k_w") return numbers(c.attitude_gains.k_w);
  if (field == "lqr.q") return numbers(c.lqr.q);
  if (field == "lqr.r") return numbers(c.lqr.r);
  return {};
}

std::string apply_world_field(WindDesc& wind, std::string_view field, const FieldValue& value) {
  const FieldSpec* spec = find_field(field);
  if (!spec || spec->scope != Scope::world) return "not a world field";
  if (std::string why = check_value(*spec, value); !why.empty()) return why;
  if (field == "wind.velocity") wind.velocity = as_vector(value);
  else wind.turbulence = value.numbers[0];
  return {};
}

}  // namespace dronesim
