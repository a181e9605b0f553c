#include "engine/scene.hpp"

#include "config/assets.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "controllers/lqr.hpp"
#include "config/controller_config.hpp"
#include "config/yaml_map.hpp"
#include "engine/obstacles.hpp"
#include "engine/swarm.hpp"
#include "engine/tunable.hpp"

namespace dronesim {
namespace fs = std::filesystem;

int Scene::drone_index(const std::string& drone_name) const {
  for (std::size_t i = 0; i < drones.size(); ++i) {
    if (drones[i].name == drone_name) return static_cast<int>(i);
  }
  return -1;
}

std::string find_model_file(const std::string& model, const std::string& scene_file) {
  if (model.ends_with(".yaml") || model.ends_with(".urdf") || model.find('/') != std::string::npos) {
    const fs::path p = fs::path(scene_file).parent_path() / model;
    return fs::exists(p) ? p.string() : model;
  }
  const std::string yaml = find_asset("drones/" + model + ".yaml", scene_file);
  return yaml.empty() ? find_asset("drones/" + model + ".urdf", scene_file) : yaml;
}

namespace {

constexpr double kMaxSeed = 9007199254740992.0;  // 2^53: every whole number up to it is exact in a double
// Formation changes solve an n x n assignment (the Hungarian algorithm, O(n^3) time, n^2
// memory): at most this many drones in a group that changes formation, and at most this much
// work (the sum of n^3) over a scene's formation changes; 2000 drones take about 2 s here.
constexpr std::size_t kMaxFormationDrones = 2000;
constexpr double kMaxCoordinate = 1e6;  ///< m: where a drone may start, on each axis
/// Scripted and world events in one scene file.
constexpr std::size_t kMaxEvents = 100000;
/// A path's waypoints, each: its minimum-snap solve is linear in them (about 50 us each).
constexpr std::size_t kMaxPathWaypoints = 20000;
/// ...and all the paths of one scene file together (a group's shared path counts once).
constexpr long kMaxSceneWaypoints = 100000;
/// The waypoints solved so far while one scene file loads (none outside load_scene).
thread_local long* g_scene_waypoints = nullptr;
constexpr double kMaxFormationWork = 4.0 * 2000.0 * 2000.0 * 2000.0;

bool has_control(const std::string& s) {
  for (const char c : s) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) return true;
  }
  return false;
}

/// Where each drone's position was given, for errors about it.
struct PositionSource {
  YAML::Mark mark;
  std::string field;  ///< "drones[3].position", "groups[0] (drone swarm_012)"
};

/// Drones may not start inside one another (engine/swarm.hpp's first_overlap), nor farther than
/// kMaxCoordinate from the origin; the first drone in order that breaks either is reported.
void check_overlaps(const Scene& s, const std::vector<PositionSource>& sources, const std::string& path) {
  const auto fail = [&](std::size_t i, const std::string& what) {
    const YAML::Mark m = sources[i].mark;
    throw InputError(path, m.line >= 0 ? m.line + 1 : 1, m.column >= 0 ? m.column + 1 : 1, sources[i].field, what);
  };
  // Also what keeps the grid's cell indices within a long long.
  std::size_t far = s.drones.size();
  for (std::size_t i = 0; i < s.drones.size() && far == s.drones.size(); ++i) {
    if (s.drones[i].init.p_W.cwiseAbs().maxCoeff() > kMaxCoordinate) far = i;
  }
  if (const auto hit = first_overlap(s.drones, far)) {
    fail(hit->first, "overlaps drone '" + s.drones[hit->second].name + "' (their collision boxes intersect)");
  }
  if (far < s.drones.size()) fail(far, "farther than 1e6 m from the origin");
}

Eigen::Quaterniond read_attitude(const YamlMap& d) {
  if (d.has("orientation") && d.has("rpy")) d.fail("rpy", "give either orientation or rpy, not both");
  if (d.has("orientation")) {
    const Eigen::VectorXd q = d.vector("orientation", 4);
    if (q.norm() < 1e-6) d.fail("orientation", "quaternion must not be zero");
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  const Eigen::Vector3d rpy = d.vec3("rpy", Eigen::Vector3d::Zero());
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

/// A scripted input (click, key, set, select) from a scene's events list.
InputEvent read_input_event(const YamlMap& e, const Scene& s, long tick) {
  InputEvent in;
  in.tick = tick;
  const auto no_other = [&](std::initializer_list<const char*> keys, const char* kind) {
    for (const char* k : keys) {
      if (e.has(k)) e.fail(k, std::string("does not belong to a ") + kind + " event");
    }
  };
  if (e.has("click")) {
    no_other({"drone", "yaw"}, "click");
    in.kind = InputEvent::Kind::click;
    const Eigen::VectorXd px = e.vector("click", 2);
    if ((px.array() < 0.0).any()) e.fail("click", "pixel coordinates must not be negative");
    in.pixel = px;
    in.shift = e.boolean("shift", false);
  } else if (e.has("key")) {
    no_other({"drone", "yaw", "shift"}, "key");
    in.kind = InputEvent::Kind::key;
    in.key = e.string("key");
    const auto& keys = known_keys();
    if (std::find(keys.begin(), keys.end(), in.key) == keys.end()) {
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      e.fail("key", "unknown key '" + in.key + "' (expected one of: " + list + ")");
    }
  } else if (e.has("select")) {
    no_other({"drone", "yaw", "shift"}, "select");
    in.kind = InputEvent::Kind::select;
    const YAML::Node list = e.get("select");
    if (!list.IsSequence() || list.size() == 0) e.fail("select", "expected a non-empty list of drone names");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string name = list[k].IsScalar() ? list[k].Scalar() : "";
      if (s.drone_index(name) < 0) e.fail_at(list[k], e.field("select") + "[" + std::to_string(k) + "]", "no drone named '" + name + "'");
      in.names.push_back(name);
    }
  } else {
    no_other({"drone", "yaw", "shift"}, "set");
    in.kind = InputEvent::Kind::set;
    const YamlMap set = e.map("set");
    in.field = set.string("field");
    const FieldSpec* spec = find_field(in.field);
    if (!spec) {
      std::string list;
      for (const FieldSpec& f : field_specs()) list += (list.empty() ? "" : ", ") + f.name;
      set.fail("field", "unknown field '" + in.field + "' (expected one of: " + list + ")");
    }
    if (spec->scope == FieldSpec::Scope::world) {
      if (set.has("drone")) set.fail("drone", "'" + in.field + "' is a world field");
    } else {
      in.drone = set.string("drone");
      if (s.drone_index(in.drone) < 0) set.fail("drone", "no drone named '" + in.drone + "'");
    }
    if (!set.get("value")) set.fail("value", "required field is missing");
    if (spec->type == FieldSpec::Type::choice) {
      in.value.text = set.string("value");
    } else if (spec->type == FieldSpec::Type::toggle) {
      in.value.numbers = {set.boolean("value") ? 1.0 : 0.0};
    } else if (spec->size == 1) {
      in.value.numbers = {set.number("value")};
    } else {
      const Eigen::VectorXd n = set.vector("value", spec->size);
      in.value.numbers.assign(n.data(), n.data() + n.size());
    }
    if (const std::string why = check_value(*spec, in.value); !why.empty()) set.fail("value", why);
    // A loop rate must divide physics_hz whatever else the script sets (the world would keep
    // the old controller at run time): refused here, as the panel refuses it.
    if ((in.field == "rate_hz" || in.field == "position_rate_hz") && !ctrl::divides_rate(in.value.numbers[0], s.world.physics_hz)) {
      set.fail("value", in.field + " " + ctrl::format_number(in.value.numbers[0]) + " Hz does not divide physics_hz (" +
                            ctrl::format_number(s.world.physics_hz) + " Hz) evenly");
    }
    set.finish();
  }
  return in;
}

/// A list of 3-vectors (waypoints).
std::vector<Eigen::Vector3d> read_points(const YamlMap& m, const char* key) {
  const YAML::Node n = m.get(key);
  if (!n.IsSequence() || n.size() < 2) m.fail(key, "expected a list of at least 2 points [x, y, z]");
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string f = m.field(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsSequence() || n[i].size() != 3) m.fail_at(n[i], f, "expected a point [x, y, z]");
    out.emplace_back(m.number_at(n[i][0], f), m.number_at(n[i][1], f), m.number_at(n[i][2], f));
  }
  return out;
}

/// `trajectory: {type: ..., ...}`. `origin` is where a drone is (the default start of a line
/// and centre of the periodic shapes); `t0` is added to `start` (an event's time).
TrajectoryDesc read_trajectory(const YamlMap& t, const Eigen::Vector3d& origin, double t0) {
  TrajectoryDesc d;
  const std::string type = t.string("type");
  const auto period = [&] {
    const double T = t.positive("period");
    if (T < 0.1) t.fail("period", "must be at least 0.1 s");
    return T;
  };
  // Where a trajectory goes is bounded as where a drone may start is (kMaxCoordinate per axis).
  const auto place = [&](const char* key, std::optional<Eigen::Vector3d> fallback = std::nullopt) {
    const Eigen::Vector3d p = t.vec3(key, fallback);
    if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinate)) t.fail(key, "farther than 1e6 m from the origin");
    return p;
  };
  const auto size = [&](const char* key) {
    const double v = t.positive(key);
    if (v > kMaxCoordinate) t.fail(key, "more than 1e6 m");
    return v;
  };
  if (type == "hold") {
    d.shape = ctrl::make_hold(place("position", origin));
  } else if (type == "line") {
    const double T = t.positive("duration");
    d.shape = ctrl::make_line(place("from", origin), place("to"), T);
  } else if (type == "circle" || type == "helix") {
    const double r = size("radius");
    const double T = period();
    d.shape = ctrl::make_circle(place("center", origin), r, T, t.number("phase", 0.0), type == "helix" ? t.number("climb") : 0.0);
  } else if (type == "lissajous" || type == "figure8") {
    const Eigen::Vector3d amp = t.vec3("amplitude");
    if (amp.cwiseAbs().maxCoeff() > kMaxCoordinate) t.fail("amplitude", "more than 1e6 m");
    const double T = period();
    d.shape = ctrl::make_lissajous(place("center", origin), amp, T, t.number("phase", 0.0));
  } else if (type == "path") {
    const std::vector<Eigen::Vector3d> w = read_points(t, "waypoints");
    if (w.size() > kMaxPathWaypoints) t.fail("waypoints", "more than 20000 waypoints in one path");
    if (g_scene_waypoints && (*g_scene_waypoints += static_cast<long>(w.size())) > kMaxSceneWaypoints) {
      t.fail("waypoints", "the scene's paths have more than 100000 waypoints in all");
    }
    for (const Eigen::Vector3d& p : w) {
      if (!(p.cwiseAbs().maxCoeff() <= kMaxCoordinate)) t.fail("waypoints", "a waypoint farther than 1e6 m from the origin");
    }
    const Eigen::VectorXd times = t.vector("times", static_cast<int>(w.size()));
    if (times[0] != 0.0) t.fail("times", "the first time must be 0");
    for (Eigen::Index i = 1; i < times.size(); ++i) {
      if (!(times[i] > times[i - 1] + 1e-3)) t.fail("times", "must increase, by at least 1 ms a step");
    }
    const std::string order = t.string("order", "snap");
    if (order != "snap" && order != "jerk") t.fail("order", "expected snap or jerk");
    d.shape = ctrl::make_path(w, std::vector<double>(times.data(), times.data() + times.size()), order == "snap" ? 4 : 3);
    if (!d.shape) t.fail("waypoints", "no polynomial path through these waypoints and times");
  } else {
    t.fail("type", "unknown trajectory '" + type + "' (expected hold, line, circle, helix, lissajous, figure8 or path)");
  }
  d.start = t0 + t.non_negative("start", 0.0);
  d.loop = t.boolean("loop", false);
  d.feedforward = t.boolean("feedforward", true);
  d.ramp = t.non_negative("ramp", 0.0);
  if (d.ramp > 3600.0) t.fail("ramp", "at most 3600 s");
  if (t.has("yaw")) d.yaw = t.number("yaw");
  t.finish();
  return d;
}

/// name, duration, seed.
void read_header(const YamlMap& top, const std::string& path, Scene& s) {
  s.file = path;
  s.name = top.string("name", fs::path(path).stem().string());
  // The name is also the default output folder out/NAME: a plain file name only.
  if (s.name == "." || s.name == ".." || s.name.find_first_of("/\\") != std::string::npos || has_control(s.name)) {
    top.fail("name", "must be a plain file name (no '/', no control characters, not '.' or '..')");
  }
  s.duration = top.positive("duration", 10.0);
  const double seed = top.non_negative("seed", 0.0);
  if (seed != std::floor(seed) || seed > kMaxSeed) top.fail("seed", "must be a whole number from 0 to 2^53");
  s.seed = static_cast<std::uint64_t>(seed);
}

/// `dryden: {intensity: light|moderate|severe}` or `dryden: {w20: m/s}`.
DrydenDesc read_dryden(const YamlMap& wind) {
  const YamlMap d = wind.map("dryden");
  DrydenDesc out;
  out.enabled = true;
  if (d.has("intensity") == d.has("w20")) d.fail("intensity", "give either intensity (light, moderate, severe) or w20 (m/s)");
  if (d.has("w20")) {
    out.w20 = d.non_negative("w20");
    if (out.w20 > 100.0) d.fail("w20", "at most 100 m/s");
  } else {
    out.intensity = d.string("intensity");
    constexpr double kKnot = 1852.0 / 3600.0;  // m/s
    if (out.intensity == "light") out.w20 = 15.0 * kKnot;
    else if (out.intensity == "moderate") out.w20 = 30.0 * kKnot;
    else if (out.intensity == "severe") out.w20 = 45.0 * kKnot;
    else d.fail("intensity", "unknown intensity '" + out.intensity + "' (expected light, moderate or severe)");
  }
  if (wind.has("turbulence") && wind.number("turbulence") > 0.0) {
    wind.fail("turbulence", "give either turbulence (Ornstein-Uhlenbeck gusts) or dryden, not both");
  }
  d.finish();
  return out;
}

void read_world(const YamlMap& w, Scene& s) {
  s.world.physics_hz = w.positive("physics_hz", s.world.physics_hz);
  if (s.world.physics_hz > 1e6) w.fail("physics_hz", "must be at most 1e6 Hz");
  s.world.gravity = w.non_negative("gravity", s.world.gravity);
  s.world.ground = w.boolean("ground", s.world.ground);
  s.world.log_hz = w.positive("log_hz", s.world.log_hz);
  if (!ctrl::divides_rate(s.world.log_hz, s.world.physics_hz)) {
    w.fail("log_hz", "must divide physics_hz (" + ctrl::format_number(s.world.physics_hz) + " Hz) evenly");
  }
  s.world.crash_speed = w.positive("crash_speed", s.world.crash_speed);
  if (w.has("downwash")) {
    const YamlMap dw = w.map("downwash");
    DownwashDesc& d = s.world.downwash;
    d.enabled = dw.boolean("enabled", true);
    d.coefficients = dw.vec3("coefficients", d.coefficients);
    if (d.coefficients[0] < 0.0) dw.fail("coefficients", "k1 (the force scale, N) must not be negative");
    if (d.coefficients[1] == 0.0 && d.coefficients[2] == 0.0) {
      dw.fail("coefficients", "k2 and k3 both 0: the wake's width k2 dz + k3 would be zero at every height");
    }
    d.max_height = dw.positive("max_height", d.max_height);
    if (d.max_height > 100.0) dw.fail("max_height", "must be at most 100 m");
    dw.finish();
  }
  if (w.has("wind")) {
    const YamlMap wind = w.map("wind");
    s.world.wind.velocity = wind.vec3("velocity", s.world.wind.velocity);
    s.world.wind.turbulence = wind.non_negative("turbulence", 0.0);
    s.world.wind.turbulence_tau = wind.positive("turbulence_tau", 1.0);
    if (wind.has("dryden")) s.world.wind.dryden = read_dryden(wind);
    wind.finish();
  }
  w.finish();
}

/// Models and LQR designs shared by the drones of one scene: a model file is read once, and a
/// hover LQR is solved once per model and weights (the World reuses the design).
struct SharedParts {
  std::map<std::string, std::shared_ptr<const QuadrotorModel>> models;
  std::map<std::string, std::shared_ptr<const std::vector<DroneVisual>>> visuals;  ///< by model file
  std::vector<std::shared_ptr<const ctrl::LqrDesign>> designs;
  std::vector<std::pair<const QuadrotorModel*, ctrl::LqrSettings>> design_keys;
};

std::shared_ptr<const ctrl::LqrDesign> hover_design(SharedParts& parts, const QuadrotorModel& model, const ctrl::LqrSettings& lqr,
                                                    double gravity) {
  for (std::size_t k = 0; k < parts.designs.size(); ++k) {
    const auto& [m, settings] = parts.design_keys[k];
    if (m == &model && settings.q == lqr.q && settings.r == lqr.r && settings.gain_scale == lqr.gain_scale) return parts.designs[k];
  }
  parts.design_keys.emplace_back(&model, lqr);
  parts.designs.push_back(std::make_shared<const ctrl::LqrDesign>(ctrl::design_hover_lqr(model.vehicle(gravity), lqr)));
  return parts.designs.back();
}

/// `shared_path`: a group's path, solved once for all its drones (its trajectory node is that path).
DroneDesc read_drone(const YamlMap& d, std::size_t i, const std::string& path, const Scene& s, SharedParts& parts,
                     std::set<std::string>& names, const TrajectoryDesc* shared_path = nullptr) {
  DroneDesc dd;
  dd.name = d.string("name", "d" + std::to_string(i));
  if (!names.insert(dd.name).second) d.fail("name", "duplicate drone name '" + dd.name + "'");
  if (dd.name.find_first_of(",\"") != std::string::npos || has_control(dd.name)) {
    d.fail("name", "must not contain commas, quotes or control characters");
  }

  const std::string model = d.string("model");
  const std::string model_file = find_model_file(model, path);
  if (model_file.empty()) d.fail("model", "unknown model '" + model + "' (no assets/drones/" + model + ".yaml or .urdf)");
  auto it = parts.models.find(model_file);
  if (it == parts.models.end()) {
    it = parts.models.emplace(model_file, std::make_shared<const QuadrotorModel>(load_model(model_file))).first;
  }
  dd.model = it->second;
  auto& visuals = parts.visuals[model_file];
  if (!visuals) {
    // Loaded once per model, here where a mesh that cannot be read is a scene's error.
    auto loaded = std::make_shared<std::vector<DroneVisual>>();
    for (const ModelVisual& v : dd.model->visuals) {
      try {
        loaded->push_back({std::make_shared<const TriangleMesh>(load_triangle_mesh(v.file)), v.pose, v.scale, v.colour, v.coloured});
      } catch (const std::runtime_error& e) {
        d.fail("model", "its visual mesh " + v.file + " cannot be drawn: " + e.what());
      }
    }
    visuals = std::move(loaded);
  }
  dd.visuals = visuals;
  if (dd.model->max_thrust() <= dd.model->mass * s.world.gravity) {
    d.fail("model", "its rotors cannot lift it at full speed in this world's gravity (" + ctrl::format_number(s.world.gravity) + " m/s^2)");
  }

  dd.init.p_W = d.vec3("position");
  if (s.world.ground && dd.init.p_W.z() < 0.0) d.fail("position", "below the ground (z < 0)");
  dd.init.q_WB = read_attitude(d);
  dd.init.v_W = d.vec3("velocity", Eigen::Vector3d::Zero());
  dd.init.w_B = d.vec3("angular_velocity", Eigen::Vector3d::Zero());
  dd.init.rotor_speed = d.has("rotor_speed") ? d.non_negative("rotor_speed") : -1.0;
  dd.target = d.vec3("target", dd.init.p_W);
  dd.yaw = d.number("yaw", 0.0);
  dd.color = d.vec3("color", dd.color);
  dd.ground_effect = d.boolean("ground_effect", dd.model->ground_effect);
  if ((dd.color.array() < 0.0).any() || (dd.color.array() > 1.0).any()) d.fail("color", "components must be in [0, 1]");

  if (d.has("trajectory")) {
    if (d.has("target")) d.fail("target", "give either target or trajectory, not both");
    dd.trajectory = shared_path ? *shared_path : read_trajectory(d.map("trajectory"), dd.init.p_W, 0.0);
  }

  if (d.has("sensors")) dd.sensors = read_sensors(d, "sensors", s.world.physics_hz, dd.model->sensors);

  dd.controller = dd.model->controller;
  if (d.has("controller")) read_controller_config(d, "controller", dd.controller);
  const char* where = d.has("controller") ? "controller" : "model";
  if (const std::string why = ctrl::validate(dd.controller, s.world.physics_hz); !why.empty()) d.fail(where, why);
  if (dd.controller.type == ctrl::ControllerType::lqr) {
    dd.lqr_design = hover_design(parts, *dd.model, dd.controller.lqr, s.world.gravity);
    if (!dd.lqr_design->care.ok) {
      d.fail(where, "LQR weights give no stabilizing Riccati solution (every mode needs a positive weight)");
    }
  }
  d.finish();
  return dd;
}

/// A layout's keys (a group's, or a formation change's). Errors at their place.
/// `altitude` defaults to `default_altitude`; a circle's radius is at `radius_key` (obstacles
/// have a radius of their own).
LayoutDesc read_layout(const YamlMap& g, double default_altitude = 1.0, const char* radius_key = "radius") {
  LayoutDesc out;
  const std::string layout = g.string("layout", "grid");
  const Eigen::Vector3d center = g.vec3("center", Eigen::Vector3d::Zero());
  const double altitude = g.number("altitude", default_altitude);
  out.base = Eigen::Vector3d(center.x(), center.y(), center.z() + altitude);
  if (layout == "grid" || layout == "line") {
    out.kind = layout == "grid" ? LayoutDesc::Kind::grid : LayoutDesc::Kind::line;
    out.spacing = g.positive("spacing", 1.0);
  } else if (layout == "circle" || layout == "helix") {
    out.kind = layout == "circle" ? LayoutDesc::Kind::circle : LayoutDesc::Kind::helix;
    out.spacing = g.positive("spacing", 1.0);
    if (g.has(radius_key)) out.radius = g.positive(radius_key);
    if (out.kind == LayoutDesc::Kind::helix) {
      out.rise = g.number("rise", 0.3);
      out.per_turn = g.positive("per_turn", 8.0);
    }
  } else if (layout == "random") {
    out.kind = LayoutDesc::Kind::random;
    const YamlMap box = g.map("box");
    out.box_min = box.vec3("min");
    out.box_max = box.vec3("max");
    box.finish();
    if ((out.box_max.array() < out.box_min.array()).any()) g.fail("box", "max must not be below min");
    out.spacing = g.positive("spacing", 1.0);
    out.seed = static_cast<std::uint64_t>(g.non_negative("seed", 0.0));
  } else if (layout == "points") {
    out.kind = LayoutDesc::Kind::points;
    out.points = read_points(g, "points");
  } else {
    g.fail("layout", "unknown layout '" + layout + "' (expected grid, line, circle, helix, random or points)");
  }
  return out;
}

/// The slots of the layout at `g`, in order. Errors at the group's keys.
std::vector<Eigen::Vector3d> read_slots(const YamlMap& g, std::size_t count, double default_altitude = 1.0,
                                        const char* radius_key = "radius") {
  const LayoutDesc layout = read_layout(g, default_altitude, radius_key);
  std::string why;
  std::vector<Eigen::Vector3d> out = layout_slots(layout, count, why);
  if (!why.empty()) g.fail("box", why);
  if (layout.kind == LayoutDesc::Kind::points && out.size() != count) {
    g.fail_at(g.get("points"), g.field("points"), "gives " + std::to_string(out.size()) + " points for count " + std::to_string(count));
  }
  return out;
}

/// `groups: [{name, count, model, layout, ...}]`: drones NAME_000, NAME_001, ... at the layout's
/// slots. Every other key is a drone key given to all of them (controller, trajectory, color,
/// yaw, ground_effect); a trajectory is relative to each drone's slot (its centre or start is
/// the slot unless given), so a group flies it in formation. Each drone is read and checked
/// like a listed one.
void read_group(const YamlMap& g, const std::string& path, Scene& s, SharedParts& parts, std::set<std::string>& names,
                std::vector<PositionSource>& sources) {
  const std::string name = g.string("name");
  const int count = g.positive_int("count");
  // Up front, before any of them is read: with the drones already in the scene.
  if (s.drones.size() + static_cast<std::size_t>(count) > kMaxDrones) g.fail("count", "more than 100000 drones in the scene");
  const std::vector<Eigen::Vector3d> slots = read_slots(g, static_cast<std::size_t>(count));
  GroupDesc group;
  group.name = name;
  group.center = g.vec3("center", Eigen::Vector3d::Zero()) + Eigen::Vector3d(0, 0, g.number("altitude", 1.0));
  for (const GroupDesc& other : s.groups) {
    if (other.name == name) g.fail("name", "duplicate group name '" + name + "'");
  }
  // The keys every drone of the group shares, copied into each drone's own map.
  YAML::Node shared(YAML::NodeType::Map);
  for (const char* k : {"model", "controller", "trajectory", "color", "yaw", "ground_effect", "rotor_speed", "sensors"}) {
    if (g.has(k)) shared[k] = g.get(k);
  }
  // Where each shared key stands in the file (the drones' copies of them have no place).
  auto origins = std::make_shared<YamlMap::Origins>();
  origins->group = g.node().Mark();
  for (const auto& kv : shared) origins->keys[kv.first.Scalar()] = g.get(kv.first.Scalar()).Mark();
  // A shared path goes through the same waypoints whatever the drone's slot: it is solved once
  // for the group (100 drones on a 60-point path loaded in 16 s when each solved its own).
  std::optional<TrajectoryDesc> shared_path;
  if (g.has("trajectory") && g.get("trajectory").IsMap() && g.get("trajectory")["type"] &&
      g.get("trajectory")["type"].IsScalar() && g.get("trajectory")["type"].Scalar() == "path") {
    shared_path = read_trajectory(g.map("trajectory"), group.center, 0.0);
  }
  // overrides: {INDEX: {drone keys}}: one drone of the group differs (a colour, a gain, a slot).
  std::map<int, YAML::Node> overrides;
  if (g.has("overrides")) {
    const YAML::Node o = g.get("overrides");
    if (!o.IsMap()) g.fail("overrides", "expected a map from drone index to drone keys");
    for (const auto& kv : o) {
      int index = -1;
      try {
        index = kv.first.as<int>();
      } catch (const YAML::Exception&) {}
      if (index < 0 || index >= count)
        g.fail_at(kv.first, g.field("overrides"), "'" + kv.first.Scalar() + "' is not a drone index from 0 to count - 1");
      if (!kv.second.IsMap()) g.fail_at(kv.second, g.field("overrides"), "expected drone keys");
      overrides[index] = kv.second;
    }
  }
  const int width = std::max(3, static_cast<int>(std::to_string(count - 1).size()));
  for (int k = 0; k < count; ++k) {
    // A copy: nodes assigned from one shared document merge their memory (quadratic in count).
    YAML::Node d = YAML::Clone(shared);
    std::string index = std::to_string(k);
    index.insert(0, static_cast<std::size_t>(width) - index.size(), '0');
    d["name"] = name + "_" + index;
    const Eigen::Vector3d& p = slots[static_cast<std::size_t>(k)];
    YAML::Node pos(YAML::NodeType::Sequence);
    pos.SetStyle(YAML::EmitterStyle::Flow);
    for (int a = 0; a < 3; ++a) pos.push_back(p[a]);
    d["position"] = pos;
    if (const auto o = overrides.find(k); o != overrides.end()) {
      for (const auto& kv : o->second) d[kv.first.Scalar()] = kv.second;
    }
    const std::string field = g.path() + ".drone[" + std::to_string(k) + "]";
    group.members.push_back(static_cast<int>(s.drones.size()));
    group.slots.push_back(p);
    YamlMap dm(d, path, field);
    origins->prefix = field;
    dm.located_by(origins);  // the copies' errors point where the group gave the key
    const bool own_trajectory = overrides.count(k) && static_cast<const YAML::Node&>(overrides.at(k))["trajectory"];
    s.drones.push_back(read_drone(dm, s.drones.size(), path, s, parts, names, own_trajectory || !shared_path ? nullptr : &*shared_path));
    sources.push_back({g.node().Mark(), field + " (" + d["name"].Scalar() + ")"});
  }
  s.groups.push_back(std::move(group));
  g.finish();
}

/// One entry of `obstacles:`; with `count`, that many copies standing on a layout's slots
/// (their lowest point at the slot), named NAME_000, NAME_001, ...
void read_obstacle(const YamlMap& o, const std::string& path, Scene& s, std::map<std::string, std::shared_ptr<const TriangleMesh>>& meshes,
                   std::set<std::string>& names) {
  ObstacleDesc d;
  d.name = o.string("name", "obstacle" + std::to_string(s.obstacles.size()));
  if (d.name.empty() || d.name.find_first_of(",\"/\\") != std::string::npos || has_control(d.name)) {
    o.fail("name", "must not be empty nor contain commas, quotes, slashes or control characters");
  }
  const std::string shape = o.string("shape");
  const auto length = [&](const char* key) {
    const double v = o.positive(key);
    if (v > 1e4) o.fail(key, "more than 10 km");
    return v;
  };
  double half_height = 0.0;  // from the centre down to the lowest point (standing on a slot)
  if (shape == "box") {
    d.shape = ObstacleDesc::Shape::box;
    d.size = o.vec3("size");
    if ((d.size.array() <= 0.0).any() || d.size.maxCoeff() > 1e4) o.fail("size", "side lengths must be positive, at most 10 km");
    half_height = 0.5 * d.size.z();
  } else if (shape == "cylinder") {
    d.shape = ObstacleDesc::Shape::cylinder;
    d.radius = length("radius");
    d.height = length("height");
    half_height = 0.5 * d.height;
  } else if (shape == "sphere") {
    d.shape = ObstacleDesc::Shape::sphere;
    d.radius = length("radius");
    half_height = d.radius;
  } else if (shape == "mesh") {
    d.shape = ObstacleDesc::Shape::mesh;
    const std::string file = o.string("file");
    const double scale = o.positive("scale", 1.0);
    if (scale > 1e4) o.fail("scale", "at most 1e4");
    // Relative to the scene's folder, else to the working directory, else an asset (assets/...).
    std::string found = (fs::path(path).parent_path() / file).string();
    if (!fs::exists(found)) found = fs::exists(file) ? file : find_asset(file.starts_with("assets/") ? file.substr(7) : file, path);
    if (found.empty() || !fs::is_regular_file(found)) o.fail("file", "no mesh file '" + file + "'");
    check_input_file(found, kMaxInputBytes);
    const std::string key = found + "@" + ctrl::format_number(scale);
    auto it = meshes.find(key);
    if (it == meshes.end()) {
      try {
        it = meshes.emplace(key, std::make_shared<const TriangleMesh>(load_triangle_mesh(found, scale))).first;
      } catch (const std::runtime_error& e) {
        o.fail("file", e.what());
      }
    }
    d.mesh = it->second;
    if (d.mesh->bounds().sizes().maxCoeff() > 1e4) o.fail("scale", "the mesh is more than 10 km across");
    half_height = -static_cast<double>(d.mesh->bounds().min().z());
  } else {
    o.fail("shape", "unknown shape '" + shape + "' (expected box, cylinder, sphere or mesh)");
  }
  d.q_WO = read_attitude(o);
  d.color = o.vec3("color", d.color);
  if ((d.color.array() < 0.0).any() || (d.color.array() > 1.0).any()) o.fail("color", "components must be in [0, 1]");
  std::vector<Eigen::Vector3d> centres;
  if (o.has("count")) {
    if (o.has("position")) o.fail("position", "with count, the layout places them (center, altitude)");
    const int count = o.positive_int("count");
    if (count > 100000) o.fail("count", "at most 100000 obstacles");
    for (const Eigen::Vector3d& slot : read_slots(o, static_cast<std::size_t>(count), 0.0, "layout_radius")) {
      centres.push_back(slot + Eigen::Vector3d(0.0, 0.0, half_height));
    }
  } else {
    for (const char* k : {"layout", "box", "spacing", "seed", "center", "altitude", "points", "layout_radius"}) {
      if (o.has(k)) o.fail(k, "belongs to a layout, which needs count");
    }
    centres.push_back(o.vec3("position"));
  }
  const YAML::Node trajectory = o.get("trajectory");
  const int width = std::max(3, static_cast<int>(std::to_string(centres.size() - 1).size()));
  for (std::size_t k = 0; k < centres.size(); ++k) {
    ObstacleDesc one = d;
    if (o.has("count")) {
      std::string index = std::to_string(k);
      index.insert(0, static_cast<std::size_t>(width) - index.size(), '0');
      one.name = d.name + "_" + index;
    }
    if (!names.insert(one.name).second) o.fail("name", "duplicate obstacle name '" + one.name + "'");
    one.position = centres[k];
    if (!(one.position.cwiseAbs().maxCoeff() <= kMaxCoordinate)) o.fail("position", "farther than 1e6 m from the origin");
    if (trajectory) one.trajectory = read_trajectory(o.map("trajectory"), one.position, 0.0);
    s.obstacles.push_back(std::move(one));
  }
  if (s.obstacles.size() > 100000) o.fail("count", "more than 100000 obstacles in the scene");
  o.finish();
}

void read_obstacles(const YamlMap& top, const std::string& path, Scene& s) {
  const YAML::Node list = top.get("obstacles");
  if (!list.IsSequence()) top.fail("obstacles", "expected a list of obstacles");
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    read_obstacle(YamlMap(list[i], path, "obstacles[" + std::to_string(i) + "]"), path, s, meshes, names);
  }
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) s.obstacles[k].id = s.obstacle_id(k);
}

/// `wind`: the world's wind changes (a gust, a calm), for every drone, so no drone key.
EventDesc read_wind_event(const YamlMap& e, const Scene& s, double t, long tick) {
  EventDesc ev;
  ev.t = t;
  ev.tick = tick;
  ev.kind = EventDesc::Kind::wind;
  const YamlMap wind = e.map("wind");
  ev.wind.velocity = wind.vec3("velocity", s.world.wind.velocity);
  ev.wind.turbulence = wind.non_negative("turbulence", s.world.wind.turbulence);
  ev.wind.turbulence_tau = wind.positive("turbulence_tau", s.world.wind.turbulence_tau);
  ev.wind.dryden = wind.has("dryden") ? read_dryden(wind) : s.world.wind.dryden;
  if (wind.has("front")) {
    // A gust front sweeping through: {direction, speed, from}.
    const YamlMap f = wind.map("front");
    const Eigen::Vector3d dir = f.vec3("direction");
    if (dir.norm() < 1e-9) f.fail("direction", "must not be zero");
    ev.front_direction = dir.normalized();
    ev.front_speed = f.positive("speed");
    ev.front_from = f.number("from", 0.0);
    f.finish();
  }
  wind.finish();
  if (e.has("drone")) e.fail("drone", "a wind event is for the whole world");
  return ev;
}

/// Where each group is in the script as it is read (formation changes come in time order):
/// reading state, not part of the loaded Scene.
struct FormationState {
  std::vector<Eigen::Vector3d> slots;  ///< the members' slots after the last formation change read
  double last_t = -1.0;                ///< s
};

/// `formation`: a group takes a new layout (engine/swarm.hpp's formation_change), bounded in
/// group size and in the scene's total assignment work.
void read_formation_event(const YamlMap& e, Scene& s, double t, long tick, std::map<std::string, FormationState>& state, double& work) {
  const std::string gname = e.string("group");
  const GroupDesc* group = nullptr;
  for (const GroupDesc& gd : s.groups) {
    if (gd.name == gname) group = &gd;
  }
  if (!group) e.fail("group", "no group named '" + gname + "'");
  FormationState& at = state.try_emplace(gname, FormationState{group->slots, -1.0}).first->second;
  if (t <= at.last_t) e.fail("t", "formation changes of a group must come in time order");
  at.last_t = t;
  const YamlMap f = e.map("formation");
  const std::size_t n = group->members.size();
  if (n > kMaxFormationDrones) {
    e.fail("group", "formation changes are for groups of at most " + std::to_string(kMaxFormationDrones) +
                        " drones (the slot assignment costs n^3); '" + gname + "' has " + std::to_string(n));
  }
  work += std::pow(static_cast<double>(n), 3.0);
  if (work > kMaxFormationWork) {
    e.fail("formation", "the scene's formation changes add up to more than four of 2000 drones (the slot assignment costs n^3 each)");
  }
  const std::vector<Eigen::Vector3d> next = read_slots(f, n);
  if (s.world.ground) {
    for (const Eigen::Vector3d& p : next) {
      if (p.z() < 0.0)
        f.fail(f.has("altitude") ? "altitude" : "layout", "puts a slot below the ground (z = " + ctrl::format_number(p.z()) + " m)");
    }
  }
  const double transit = f.positive("transit");
  f.finish();
  for (EventDesc& ev : formation_change(group->members, at.slots, next, t, tick, transit)) s.events.push_back(std::move(ev));
}

/// `push`, `target`, `trajectory` or `fault`: for one drone, or for every drone of a group (a
/// target moves the formation: each drone keeps its offset from the group's centre; a trajectory
/// is flown about each slot).
void read_drone_event(const YamlMap& e, Scene& s, double t, long tick) {
  std::vector<int> who_all;
  const GroupDesc* group = nullptr;
  if (e.has("group")) {
    if (e.has("drone")) e.fail("drone", "give either drone or group, not both");
    const std::string gname = e.string("group");
    for (const GroupDesc& gd : s.groups) {
      if (gd.name == gname) group = &gd;
    }
    if (!group) e.fail("group", "no group named '" + gname + "'");
    who_all = group->members;
  } else {
    const std::string who = e.string("drone");
    const int index = s.drone_index(who);
    if (index < 0) e.fail("drone", "no drone named '" + who + "'");
    who_all = {index};
  }
  for (const int who : who_all) {
    EventDesc ev;
    ev.t = t;
    ev.tick = tick;
    ev.drone = who;
    if (e.has("push")) {
      const YamlMap p = e.map("push");
      ev.kind = EventDesc::Kind::push;
      ev.force = p.vec3("force");
      ev.duration = p.positive("duration");
      if (ev.duration * s.world.physics_hz > kMaxTicks) p.fail("duration", "longer than the limit of 1e12 physics ticks");
      p.finish();
      if (e.has("yaw")) e.fail("yaw", "yaw belongs to a target event");
    } else if (e.has("trajectory")) {
      ev.kind = EventDesc::Kind::trajectory;
      ev.trajectory = std::make_shared<const TrajectoryDesc>(
          read_trajectory(e.map("trajectory"), s.drones[static_cast<std::size_t>(ev.drone)].init.p_W, t));
      if (e.has("yaw")) e.fail("yaw", "give the heading inside the trajectory");
    } else if (e.has("fault")) {
      ev.kind = EventDesc::Kind::fault;
      const YamlMap f = e.map("fault");
      const double rotor = f.number("rotor");
      if (rotor != std::floor(rotor) || rotor < 1 || rotor > 4) f.fail("rotor", "expected 1, 2, 3 or 4 (w1..w4 in telemetry)");
      ev.rotor = static_cast<int>(rotor) - 1;
      ev.stuck_speed = f.has("stuck_at") ? f.non_negative("stuck_at") : -1.0;
      const double w_max = s.drones[static_cast<std::size_t>(ev.drone)].model->w_max;
      if (ev.stuck_speed > w_max) f.fail("stuck_at", "beyond the model's w_max (" + ctrl::format_number(w_max) + " rad/s)");
      ev.thrust_factor = f.number("thrust", f.has("stuck_at") ? 1.0 : 0.0);
      if (ev.thrust_factor < 0.0 || ev.thrust_factor > 1.0) f.fail("thrust", "the share of thrust left, from 0 to 1");
      f.finish();
      if (e.has("yaw")) e.fail("yaw", "yaw belongs to a target event");
    } else {
      ev.kind = EventDesc::Kind::target;
      ev.target = e.vec3("target");
      if (group) ev.target += s.drones[static_cast<std::size_t>(who)].init.p_W - group->center;
      if (e.has("yaw")) ev.yaw = e.number("yaw");
    }
    // Keys of scripted input do not belong here.
    for (const char* k : {"shift"}) {
      if (e.has(k)) e.fail(k, "does not belong to a push or target event");
    }
    s.events.push_back(ev);
  }
}

void read_events(const YamlMap& top, const std::string& path, Scene& s) {
  const YAML::Node events = top.get("events");
  if (!events.IsSequence()) top.fail("events", "expected a list of events");
  // Linear to load, but yaml-cpp takes about 70 us an event: 1e5 of them is 7 s.
  if (events.size() > kMaxEvents) top.fail("events", "more than 100000 events");
  double formation_work = 0.0;
  std::map<std::string, FormationState> formations;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const YamlMap e(events[i], path, "events[" + std::to_string(i) + "]");
    const double t = e.non_negative("t");
    if (t * s.world.physics_hz > kMaxTicks) e.fail("t", "later than the limit of 1e12 physics ticks");
    const long tick = std::lround(t * s.world.physics_hz);
    int kinds = 0;
    for (const char* k : {"push", "target", "trajectory", "fault", "formation", "wind", "click", "key", "set", "select"}) {
      kinds += e.has(k) ? 1 : 0;
    }
    if (kinds != 1) {
      e.fail("t", "an event is exactly one of push, target, trajectory, fault, formation, wind, click, key, set or select");
    }
    if (e.has("wind")) s.events.push_back(read_wind_event(e, s, t, tick));
    else if (e.has("formation")) read_formation_event(e, s, t, tick, formations, formation_work);
    else if (e.has("push") || e.has("target") || e.has("trajectory") || e.has("fault")) read_drone_event(e, s, t, tick);
    else s.inputs.push_back(read_input_event(e, s, tick));
    e.finish();
  }
  std::stable_sort(s.events.begin(), s.events.end(), [](const EventDesc& a, const EventDesc& b) { return a.tick < b.tick; });
  std::stable_sort(s.inputs.begin(), s.inputs.end(), [](const InputEvent& a, const InputEvent& b) { return a.tick < b.tick; });
}

void read_camera(const YamlMap& c, Scene& s) {
  CameraDesc& cam = s.camera;
  cam.mode = c.string("mode", cam.mode);
  if (cam.mode != "fixed" && cam.mode != "follow" && cam.mode != "orbit") {
    c.fail("mode", "unknown camera mode '" + cam.mode + "' (expected fixed, follow or orbit)");
  }
  cam.position = c.vec3("position", cam.position);
  cam.look_at = c.vec3("look_at", cam.look_at);
  cam.follow = c.string("follow", s.drones.front().name);
  if (s.drone_index(cam.follow) < 0) c.fail("follow", "no drone named '" + cam.follow + "'");
  cam.distance = c.positive("distance", cam.distance);
  cam.fov_deg = c.positive("fov_deg", cam.fov_deg);
  if (cam.fov_deg >= 179.0) c.fail("fov_deg", "must be below 179 degrees");
  cam.orbit_period = c.positive("orbit_period", cam.orbit_period);
  cam.shadows = c.boolean("shadows", cam.shadows);
  cam.targets = c.boolean("targets", cam.targets);
  cam.trails = c.boolean("trails", cam.trails);
  cam.trail_seconds = c.positive("trail_seconds", cam.trail_seconds);
  cam.wind_arrow = c.boolean("wind_arrow", cam.wind_arrow);
  c.finish();
}

}  // namespace

TrajectoryDesc parse_trajectory(const YAML::Node& node, const Eigen::Vector3d& origin, double t0, const std::string& where) {
  return read_trajectory(YamlMap(node, where, "trajectory"), origin, t0);
}

std::vector<ObstacleDesc> parse_obstacles(const YAML::Node& entry, const std::string& where, const std::string& scene_file) {
  Scene s;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> meshes;
  std::set<std::string> names;
  read_obstacle(YamlMap(entry, scene_file, where), scene_file, s, meshes, names);
  return s.obstacles;
}

Scene load_scene(const std::string& path) { return load_scene(load_yaml_file(path), path); }

Scene load_scene(const YAML::Node& root, const std::string& path) {
  const YamlMap top(root, path, "");
  long waypoints = 0;
  g_scene_waypoints = &waypoints;
  struct Reset {
    ~Reset() { g_scene_waypoints = nullptr; }
  } reset;
  Scene s;
  read_header(top, path, s);
  if (top.has("world")) read_world(top.map("world"), s);
  if (s.duration * s.world.physics_hz > kMaxTicks) top.fail("duration", "longer than the limit of 1e12 physics ticks");

  const YAML::Node drones = top.get("drones");
  const YAML::Node groups = top.get("groups");
  if (!drones && !groups) top.fail("drones", "required field is missing (list drones, or generate them with groups)");
  if (drones && (!drones.IsSequence() || drones.size() == 0)) top.fail("drones", "expected a non-empty list of drones");
  if (groups && (!groups.IsSequence() || groups.size() == 0)) top.fail("groups", "expected a non-empty list of groups");
  const YAML::Node& first = drones ? drones : groups;
  s.drones_line = first.Mark().line >= 0 ? first.Mark().line + 1 : 1;
  s.drones_col = first.Mark().column >= 0 ? first.Mark().column + 1 : 1;
  SharedParts parts;
  std::set<std::string> names;
  std::vector<PositionSource> sources;
  if (drones && drones.size() > kMaxDrones) top.fail("drones", "more than 100000 drones in the scene");
  for (std::size_t i = 0; drones && i < drones.size(); ++i) {
    const std::string field = "drones[" + std::to_string(i) + "]";
    s.drones.push_back(read_drone(YamlMap(drones[i], path, field), i, path, s, parts, names));
    sources.push_back({drones[i]["position"].Mark(), field + ".position"});
  }
  for (std::size_t g = 0; groups && g < groups.size(); ++g)
    read_group(YamlMap(groups[g], path, "groups[" + std::to_string(g) + "]"), path, s, parts, names, sources);
  check_overlaps(s, sources, path);
  if (top.has("obstacles")) {
    read_obstacles(top, path, s);
    if (const auto hit = first_drone_inside(s.drones, s.obstacles)) {
      const PositionSource& where = sources[hit->first];
      throw InputError(path, where.mark.line >= 0 ? where.mark.line + 1 : 1, where.mark.column >= 0 ? where.mark.column + 1 : 1,
                       where.field, "starts inside obstacle '" + s.obstacles[hit->second].name + "'");
    }
  }

  if (top.has("events")) read_events(top, path, s);
  if (top.has("camera")) read_camera(top.map("camera"), s);
  top.finish();
  return s;
}

}  // namespace dronesim
