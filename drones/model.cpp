#include "drones/model.hpp"

#include <cmath>
#include <filesystem>

#include "config/controller_config.hpp"
#include "config/yaml_map.hpp"
#include "drones/urdf.hpp"

namespace dronesim {

double QuadrotorModel::arm_length() const {
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) sum += rotor_positions.col(i).head<2>().norm();
  return sum / 4.0;
}

double QuadrotorModel::hover_speed(double gravity) const { return std::sqrt(mass * gravity / (4.0 * c_f)); }

ctrl::VehicleParams QuadrotorModel::vehicle(double gravity) const {
  ctrl::VehicleParams v;
  v.mass = mass;
  v.J = inertia.asDiagonal();
  v.gravity = gravity;
  v.max_thrust = max_thrust();
  // Rotor-induced drag scales with the sum of rotor speeds; at hover that sum is 4 w_hover.
  v.drag = drag_linear + drag_rotor * 4.0 * hover_speed(gravity);
  // Linearised, u_i = w_i^2 follows its command with the motor's own time constant, and so does
  // the wrench Fbar u.
  v.motor_tau = motor_tau;
  return v;
}

void check_model(const QuadrotorModel& q, const ModelFail& fail) {
  // Plausibility bounds (scenes/README.md): far outside them a value cannot be meant.
  if (q.mass < 1e-3 || q.mass > 1e3) fail("mass", "must be between 1 g and 1000 kg");
  if ((q.inertia.array() <= 0.0).any()) fail("inertia", "principal moments must be positive");
  if ((q.inertia.array() < 1e-9).any() || (q.inertia.array() > 1e3).any()) {
    fail("inertia", "principal moments must be between 1e-9 and 1e3 kg*m^2");
  }
  // A rigid body has Ixx + Iyy >= Izz (and cyclic); a flat body is the equality, hence the
  // rounding allowance only.
  const Eigen::Vector3d& I = q.inertia;
  const double slack = 1.0 + 1e-9;
  if (slack * (I.x() + I.y()) < I.z() || slack * (I.y() + I.z()) < I.x() || slack * (I.x() + I.z()) < I.y()) {
    fail("inertia", "violates the triangle inequality of a rigid body (Ixx + Iyy >= Izz, and cyclic)");
  }
  if (!(q.c_f > 0.0)) fail("c_f", "must be positive");
  if (!(q.c_d > 0.0)) fail("c_d", "must be positive");
  if (!(q.motor_tau >= 0.0)) fail("motor_tau", "must not be negative");
  // Published motor time constants are 10-100 ms; seconds are a typo (ms given as s).
  if (q.motor_tau > 2.0) fail("motor_tau", "more than 2 s: not a rotor's time constant (published ones are 10 to 100 ms)");
  if (q.w_max > 1e5) fail("w_max", "must be at most 1e5 rad/s (about 950 000 rpm)");
  if (!(q.w_max > q.w_min)) fail("w_max", "must exceed w_min");
  // Against standard gravity here; a scene checks its own world.gravity again.
  if (q.max_thrust() <= q.mass * ctrl::kDefaultGravity) fail("w_max", "the rotors cannot lift the vehicle at full speed");
  {
    // Relative, not absolute: Fbar's rows in their natural units (thrust per c_f, roll and pitch
    // per c_f times the mean arm, yaw per c_d), then the condition number. Rotors at y = +-1e-9 m
    // pass a determinant test but leave roll all but uncontrollable.
    Eigen::Matrix4d F = q.mixer().matrix();
    const double arm = std::max(q.arm_length(), 1e-12);
    F.row(0) /= q.c_f;
    F.row(1) /= q.c_f * arm;
    F.row(2) /= q.c_f * arm;
    F.row(3) /= q.c_d;
    const Eigen::JacobiSVD<Eigen::Matrix4d> svd(F);
    const Eigen::Vector4d sv = svd.singularValues();
    if (!(sv[3] > 1e-6 * sv[0])) {
      fail("rotors", "rotor layout gives a singular or nearly singular mixer (no independent control of thrust and torques)");
    }
  }
  if ((q.drag_linear.array() < 0.0).any()) fail("drag", "linear drag must not be negative");
  if ((q.drag_rotor.array() < 0.0).any()) fail("drag", "rotor drag must not be negative");
  if ((q.collision_half_extents.array() <= 0.0).any()) fail("collision", "half_extents must be positive");
  // Plausibility against the airframe: a rotor's reaction torque per thrust (c_d / c_f, a length)
  // is a few hundredths of a metre on real propellers, and a propeller fits its arm.
  if (q.c_d / q.c_f > q.arm_length()) {
    fail("c_d", "c_d / c_f = " + ctrl::format_number(q.c_d / q.c_f) + " m, the reaction torque per thrust, exceeds the arm (" +
                    ctrl::format_number(q.arm_length()) + " m): not a propeller");
  }
  if (!(q.prop_radius > 0.0)) fail("prop_radius", "must be positive");
  if (q.prop_radius > q.arm_length()) {
    fail("prop_radius", "larger than the arm (" + ctrl::format_number(q.arm_length()) + " m): the propellers would overlap the hub");
  }
  if (q.rotor_inertia > 0.1 * q.inertia.minCoeff()) {
    fail("rotor_inertia", "more than a tenth of the airframe's smallest moment of inertia: not a rotor");
  }
}

QuadrotorModel load_model(const std::string& path) {
  if (path.ends_with(".urdf") || path.ends_with(".URDF")) return load_urdf_model(path);
  const YAML::Node root = load_yaml_file(path);
  const YamlMap m(root, path, "");
  QuadrotorModel q;
  q.file = path;
  q.name = m.string("name", std::filesystem::path(path).stem().string());
  (void)m.has("source");  // where the numbers come from: for people, not read
  q.mass = m.positive("mass");
  q.inertia = m.vec3("inertia");
  const YAML::Node rotors = m.get("rotors");
  if (!rotors) m.fail("rotors", "required field is missing");
  if (!rotors.IsSequence() || rotors.size() != 4) m.fail_at(rotors, "rotors", "expected a list of 4 rotors");
  for (int i = 0; i < 4; ++i) {
    const YamlMap r(rotors[i], path, "rotors[" + std::to_string(i) + "]");
    q.rotor_positions.col(i) = r.vec3("position");
    const double s = r.number("spin");
    if (s != 1.0 && s != -1.0) r.fail("spin", "must be +1 or -1");
    q.spins[i] = s;
    r.finish();
  }
  q.c_f = m.positive("c_f");
  q.c_d = m.positive("c_d");
  q.motor_tau = m.non_negative("motor_tau");
  q.w_min = m.non_negative("w_min", 0.0);
  q.w_max = m.positive("w_max");
  if (m.has("drag")) {
    const YamlMap d = m.map("drag");
    q.drag_linear = d.vec3("linear", q.drag_linear);
    q.drag_rotor = d.vec3("rotor", q.drag_rotor);
    if ((q.drag_linear.array() < 0.0).any()) d.fail("linear", "must not be negative");
    if ((q.drag_rotor.array() < 0.0).any()) d.fail("rotor", "must not be negative");
    d.finish();
  }
  if (m.has("collision")) {
    const YamlMap c = m.map("collision");
    q.collision_half_extents = c.vec3("half_extents");
    if ((q.collision_half_extents.array() <= 0.0).any()) c.fail("half_extents", "must be positive");
    c.finish();
  }
  q.prop_radius = m.positive("prop_radius", q.prop_radius);
  q.ground_effect = m.boolean("ground_effect", m.has("prop_radius"));
  q.rotor_inertia = m.non_negative("rotor_inertia", 0.0);
  check_model(q, [&](std::string_view field, const std::string& what) { m.fail(field, what); });
  if (m.has("controller")) {
    read_controller_config(m, "controller", q.controller);
  }
  // The airframe's own sensors, which a drone takes by name (`sensors: [imu]`); their rates are
  // checked against the world's physics_hz where a drone takes them.
  if (m.has("sensors")) q.sensors = read_sensors(m, "sensors", kAnyRate);
  m.finish();
  return q;
}

}  // namespace dronesim
