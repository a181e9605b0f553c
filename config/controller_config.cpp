#include "config/controller_config.hpp"

#include <cmath>

namespace dronesim {
namespace {

/// The field a ctrl::validate message is about (its first word), to place the error.
std::string_view key_of(const std::string& why) {
  const std::string_view w(why);
  return w.substr(0, w.find_first_of(" :."));
}

}  // namespace

void read_controller_config(const YamlMap& parent, std::string_view key, ctrl::ControllerConfig& c) {
  const YamlMap block = parent.map(key);
  if (block.has("type")) {
    const std::string type = block.string("type");
    if (!ctrl::parse_controller_type(type, c.type)) {
      block.fail("type", "unknown controller '" + type + "' (expected cascaded, lqr, open_loop or external)");
    }
  }
  if (block.has("input")) {
    // external controllers: what the commands from outside are.
    const std::string input = block.string("input");
    if (c.type != ctrl::ControllerType::external) block.fail("input", "is for controllers of type external");
    if (!ctrl::parse_external_input(input, c.input)) {
      block.fail("input", "unknown input '" + input + "' (expected rotors, wrench or ctbr)");
    }
  }
  c.rate_gain = block.vec3("rate_gain", c.rate_gain);
  c.rate_hz = block.positive("rate_hz", c.rate_hz);
  c.position_rate_hz = block.positive("position_rate_hz", c.position_rate_hz);
  if (block.has("attitude")) {
    const std::string law = block.string("attitude");
    if (!ctrl::parse_attitude_law(law, c.attitude)) {
      block.fail("attitude", "unknown attitude law '" + law + "' (expected geometric or euler)");
    }
  }
  if (block.has("gains")) {
    const YamlMap g = block.map("gains");
    auto& p = c.position;
    p.kp = g.vec3("kp", p.kp);
    p.ki = g.vec3("ki", p.ki);
    p.kd = g.vec3("kd", p.kd);
    for (const char* k : {"kp", "ki", "kd"}) {
      if (g.has(k) && (g.vec3(k).array() < 0.0).any()) g.fail(k, "gains must not be negative");
    }
    p.i_limit = g.non_negative("i_limit", p.i_limit);
    p.i_zone = g.positive("i_zone", p.i_zone);
    p.tilt_limit = g.positive("tilt_limit", p.tilt_limit);
    if (p.tilt_limit > M_PI / 2) g.fail("tilt_limit", "must be at most pi/2 rad");
    p.d_filter_tau = g.non_negative("d_filter_tau", p.d_filter_tau);
    p.anti_windup = g.boolean("anti_windup", p.anti_windup);
    p.max_position_error = g.positive("max_position_error", p.max_position_error);
    p.brake_accel = g.positive("brake_accel", p.brake_accel);
    p.rate_feedforward = g.boolean("rate_feedforward", p.rate_feedforward);
    c.attitude_gains.k_R = g.vec3("k_R", c.attitude_gains.k_R);
    c.attitude_gains.k_w = g.vec3("k_w", c.attitude_gains.k_w);
    for (const char* k : {"k_R", "k_w"}) {
      if (g.has(k) && (g.vec3(k).array() < 0.0).any()) g.fail(k, "gains must not be negative");
    }
    g.finish();
  }
  if (block.has("lqr")) {
    const YamlMap l = block.map("lqr");
    c.lqr.q = l.vector("q", 12, Eigen::VectorXd(c.lqr.q));
    c.lqr.r = l.vector("r", 4, Eigen::VectorXd(c.lqr.r));
    if ((c.lqr.q.array() < 0.0).any()) l.fail("q", "state weights must not be negative");
    if ((c.lqr.r.array() <= 0.0).any()) l.fail("r", "input weights must be positive");
    c.lqr.gain_scale = l.positive("gain_scale", c.lqr.gain_scale);
    l.finish();
  }
  block.finish();
  // The rest (the rates dividing each other, ...) in one place, as for the window's edits.
  if (const std::string why = ctrl::validate(c); !why.empty()) block.fail(key_of(why), why);
}

}  // namespace dronesim
