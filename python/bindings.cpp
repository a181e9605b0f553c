// dronesim's Python module (the compiled half, `dronesim._core`): a Simulation is a Session, the
// same loop that `dronesim run` and `dronesim gui` drive, with numpy arrays in and out. Frames
// and units as everywhere (DESIGN.md): SI, world frame z up, quaternions (w, x, y, z) body to
// world, body rates in the body frame, rotor speeds in rad/s.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/overrides.hpp"
#include "config/yaml_map.hpp"
#include "engine/env_core.hpp"
#include "engine/scene.hpp"
#include "engine/runner.hpp"
#include "engine/session.hpp"
#include "engine/tunable.hpp"
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "render/onboard.hpp"

namespace py = pybind11;
using dronesim::InputError;

namespace {

py::object g_scene_error;  ///< dronesim.SceneError (the type)

[[noreturn]] void value_error(const std::string& what) { throw py::value_error(what); }

/// A float64 array of exactly `rows` x `cols` (or `cols` when rows == 1 and it is flat), all
/// finite; ValueError otherwise.
py::array_t<double, py::array::c_style | py::array::forcecast> checked(const py::handle& obj, py::ssize_t rows, py::ssize_t cols,
                                                                       const char* what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
    a = {};
  }
  if (!a) value_error(std::string(what) + ": expected an array of numbers");
  const bool flat_ok = rows == 1 && a.ndim() == 1 && a.shape(0) == cols;
  if (!flat_ok && !(a.ndim() == 2 && a.shape(0) == rows && a.shape(1) == cols)) {
    std::string got = "(";
    for (py::ssize_t k = 0; k < a.ndim(); ++k) got += (k ? ", " : "") + std::to_string(a.shape(k));
    value_error(std::string(what) + ": expected shape (" + std::to_string(rows) + ", " + std::to_string(cols) + "), got " + got +
                (a.ndim() == 1 ? ",)" : ")"));
  }
  const double* p = a.data();
  for (py::ssize_t k = 0; k < rows * cols; ++k) {
    if (!std::isfinite(p[k]))
      value_error(std::string(what) + ": values must be finite (NaN or infinity at index " + std::to_string(k) + ")");
  }
  return a;
}

Eigen::Vector3d vec3(const py::handle& obj, const char* what) {
  const auto a = checked(obj, 1, 3, what);
  return {a.data()[0], a.data()[1], a.data()[2]};
}

/// A Python value (dict, list, number, string, bool) as YAML, through its JSON text (JSON is YAML).
YAML::Node to_yaml(const py::handle& value) {
  const py::object json = py::module_::import("json");
  std::string text;
  try {
    text = json.attr("dumps")(value).cast<std::string>();
  } catch (const py::error_already_set& e) {
    value_error(std::string("not representable in a scene: ") + e.what());
  }
  return YAML::Load(text);
}

/// The renderer of `width` x `height` (made, or remade at a new size), with a headless GL context
/// made first where there is none.
void sized_renderer(std::unique_ptr<dronesim::HeadlessGl>& gl, std::unique_ptr<dronesim::Renderer>& renderer, int width, int height) {
  if (!gl) gl = std::make_unique<dronesim::HeadlessGl>();
  if (!renderer || renderer->options().width != width || renderer->options().height != height) {
    dronesim::RenderOptions o;
    o.width = width;
    o.height = height;
    renderer.reset();
    renderer = std::make_unique<dronesim::Renderer>(o, dronesim::default_mesh_dir());
  }
}

/// The drones of `world` now, as numpy arrays (N rows): position, velocity, quaternion (w, x,
/// y, z), body_rates, rotor_speeds, target (the setpoint), crashed, obstacle_collisions and
/// collisions (bumps into other drones).
py::dict drone_states(const dronesim::World& world) {
  const std::size_t n = world.size();
  py::array_t<double> p({n, std::size_t{3}}), v({n, std::size_t{3}}), q({n, std::size_t{4}}), w({n, std::size_t{3}}),
      rotors({n, std::size_t{4}}), target({n, std::size_t{3}});
  py::array_t<bool> crashed(static_cast<py::ssize_t>(n));
  py::array_t<int> hits(static_cast<py::ssize_t>(n)), bumps(static_cast<py::ssize_t>(n));
  auto P = p.mutable_unchecked<2>();
  auto V = v.mutable_unchecked<2>();
  auto Q = q.mutable_unchecked<2>();
  auto W = w.mutable_unchecked<2>();
  auto R = rotors.mutable_unchecked<2>();
  auto T = target.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    const dronesim::DroneRuntime& d = world.drone(i);
    const dronesim::ctrl::State x = d.quad->state();
    const auto row = static_cast<py::ssize_t>(i);
    for (int k = 0; k < 3; ++k) {
      P(row, k) = x.p_W[k];
      V(row, k) = x.v_W[k];
      W(row, k) = x.w_B[k];
      T(row, k) = d.setpoint.p_W[k];
    }
    Q(row, 0) = x.q_WB.w();
    Q(row, 1) = x.q_WB.x();
    Q(row, 2) = x.q_WB.y();
    Q(row, 3) = x.q_WB.z();
    for (int k = 0; k < 4; ++k) R(row, k) = d.quad->rotor_speeds()[k];
    crashed.mutable_at(row) = d.crashed;
    hits.mutable_at(row) = d.obstacle_collisions;
    bumps.mutable_at(row) = d.collisions;
  }
  py::dict out;
  out["position"] = p;
  out["velocity"] = v;
  out["quaternion"] = q;
  out["body_rates"] = w;
  out["rotor_speeds"] = rotors;
  out["target"] = target;
  out["crashed"] = crashed;
  out["obstacle_collisions"] = hits;
  out["collisions"] = bumps;
  return out;
}

/// The latest reading of every ray-cast sensor and IMU of `world`: {drone: {sensor: {...}}}, numpy
/// arrays. range: {"t", "range", "hit"}; lidar: {"t", "points" (n, 3) float32 in the sensor frame,
/// "ranges" (channels, points_per_channel) float32, max_range on a miss}; imu: {"t", "accel" (3,),
/// "gyro" (3,), "imu" (6,) float64}. Before a sensor's first sample, t is -1.
py::dict sensor_readings(const dronesim::World& world, const dronesim::SensorSystem* system) {
  py::dict out;
  for (std::size_t i = 0; i < world.size(); ++i) out[py::str(world.drone(i).desc->name)] = py::dict();
  const std::vector<dronesim::SensorReading> none;
  for (const dronesim::SensorReading& r : system ? system->readings() : none) {
    py::dict d;
    d["t"] = r.t;
    d["type"] = dronesim::to_string(r.desc->type);
    switch (r.desc->type) {
      case dronesim::SensorDesc::Type::range:
        d["range"] = r.range;
        d["hit"] = r.hit;
        break;
      case dronesim::SensorDesc::Type::lidar: {
        py::array_t<float> pts({static_cast<py::ssize_t>(r.points.size() / 3), py::ssize_t{3}});
        std::copy(r.points.begin(), r.points.end(), pts.mutable_data());
        py::array_t<float> ranges({static_cast<py::ssize_t>(r.desc->channels), static_cast<py::ssize_t>(r.desc->points_per_channel)});
        if (r.ranges.empty())
          std::fill(ranges.mutable_data(), ranges.mutable_data() + ranges.size(), static_cast<float>(r.desc->max_range));
        else std::copy(r.ranges.begin(), r.ranges.end(), ranges.mutable_data());
        d["points"] = pts;
        d["ranges"] = ranges;
        break;
      }
      case dronesim::SensorDesc::Type::imu: {
        py::array_t<double> accel(3), gyro(3), imu(6);
        for (int k = 0; k < 3; ++k) {
          accel.mutable_at(k) = imu.mutable_at(k) = r.accel[k];
          gyro.mutable_at(k) = imu.mutable_at(3 + k) = r.gyro[k];
        }
        d["accel"] = accel;
        d["gyro"] = gyro;
        d["imu"] = imu;
        break;
      }
      case dronesim::SensorDesc::Type::camera:
        break;
    }
    out[py::str(world.drone(r.drone).desc->name)][py::str(r.desc->name)] = d;
  }
  return out;
}

class Simulation {
 public:
  Simulation(const std::string& scene_path, std::optional<std::uint64_t> seed, const py::dict& overrides, const std::string& out_dir,
             const std::string& text, double max_work, double max_memory, double max_output)
      : telemetry_(!out_dir.empty()) {
    for (const auto& [name, v] : {std::pair{"max_work", max_work}, {"max_memory", max_memory}, {"max_output", max_output}}) {
      if (!(v > 0.0) || !std::isfinite(v)) value_error(std::string(name) + ": must be a positive number");
    }
    budget_ = {max_work, max_memory, max_output};
    // A scene file, or scene text (then scene_path names it in messages and places it for
    // finding models), and overrides by key path, as `dronesim sweep --set` applies them.
    // Text is held to the limit files are (a 20 MB text was parsed).
    if (text.size() > dronesim::kMaxInputBytes) value_error("text: larger than the 16 MiB limit for scenes");
    YAML::Node root = text.empty() ? dronesim::load_yaml_file(scene_path) : YAML::Load(text);
    for (const auto& [key, value] : overrides) {
      const std::string k = py::str(key);
      std::string error;
      const dronesim::KeyPath path = dronesim::parse_key_path(k, error);
      if (error.empty()) error = dronesim::set_at_path(root, path, to_yaml(value));
      if (!error.empty()) throw InputError("overrides", 1, 1, k, error);
    }
    scene_ = std::make_unique<dronesim::Scene>(dronesim::load_scene(root, scene_path));
    if (seed && *seed > (1ULL << 53)) value_error("seed: must be a whole number from 0 to 2^53");
    dronesim::SessionOptions so;
    so.seed = seed;
    so.out_dir = out_dir;
    session_ = std::make_unique<dronesim::Session>(*scene_, so);
    if (dronesim::OnboardCameras::needed(*scene_)) {
      // One context for the onboard cameras and render(), made here and kept current.
      gl_ = std::make_unique<dronesim::HeadlessGl>();
      cameras_ = std::make_unique<dronesim::OnboardCameras>(*scene_, dronesim::OnboardCameras::Options{out_dir, false}, false);
      session_->add_observer(cameras_.get());
    }
  }

  std::size_t size() const { return scene_->drones.size(); }
  double time() const { return session_->world().time(); }
  long ticks() const { return session_->ticks(); }
  double dt() const { return session_->world().dt(); }
  std::uint64_t seed() const { return session_->seed(); }
  const dronesim::Scene& scene() const { return *scene_; }

  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& d : scene_->drones) n.push_back(d.name);
    return n;
  }

  std::size_t index(const py::handle& who) const {
    if (py::isinstance<py::int_>(who)) {
      const long i = who.cast<long>();
      if (i < 0 || static_cast<std::size_t>(i) >= size()) value_error("drone index " + std::to_string(i) + " out of range");
      return static_cast<std::size_t>(i);
    }
    const std::string name = py::str(who);
    const int i = scene_->drone_index(name);
    if (i < 0) value_error("no drone named '" + name + "'");
    return static_cast<std::size_t>(i);
  }

  void step(long n) {
    if (n < 0) value_error("step: n must not be negative");
    live();
    within_budget("step", static_cast<double>(n));
    py::gil_scoped_release nogil;
    for (long k = 0; k < n; ++k) {
      session_->step();
      if ((k & kSignalEvery) == kSignalEvery) check_signals();
    }
  }

  long run_until(double t) {
    if (!std::isfinite(t)) value_error("run_until: t must be finite");
    live();
    const double dt = session_->world().dt();
    within_budget("run_until", std::max(0.0, std::ceil((t - session_->world().time()) / dt)));
    py::gil_scoped_release nogil;
    long taken = 0;
    while (session_->world().time() < t - 0.5 * dt && session_->step()) {
      if ((++taken & kSignalEvery) == kSignalEvery) check_signals();
    }
    return taken;
  }

  /// The CLI's run budget (ticks as drone-ticks, memory, telemetry bytes) for `more` ticks past
  /// those taken: a ValueError naming the knob, before any is stepped.
  void within_budget(const char* what, double more) const {
    try {
      dronesim::check_budget(*scene_, dronesim::estimate_cost(*scene_, static_cast<double>(session_->ticks()) + more, telemetry_), budget_);
    } catch (const dronesim::InputError& e) {
      std::string m = e.message();
      for (const auto& [flag, arg] : {std::pair{"--max-work", "max_work="}, {"--max-memory", "max_memory="}, {"--max-output", "max_output="}}) {
        if (const auto at = m.find(flag); at != std::string::npos) m.replace(at, std::string(flag).size(), std::string("Simulation(..., ") + arg + "...)");
      }
      value_error(std::string(what) + ": " + m);
    }
  }

  /// Ctrl-C (and any Python signal handler) between ticks: checked every 4096 ticks with the GIL
  /// taken back, raised as the handler's exception (KeyboardInterrupt).
  static void check_signals() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  static constexpr long kSignalEvery = 4095;
  dronesim::RunBudget budget_;

  py::dict state() const {
    live();  // after close(): refused, as step is
    py::dict out = drone_states(session_->world());
    out["time"] = time();
    return out;
  }

  /// The latest reading of every ray-cast sensor and IMU: {drone: {sensor: {...}}}, numpy arrays.
  /// range: {"t", "range", "hit"}; lidar: {"t", "points" (n, 3) float32 in the sensor frame,
  /// "ranges" (channels, points_per_channel) float32, max_range on a miss}; imu: {"t",
  /// "accel" (3,), "gyro" (3,), "imu" (6,) float64}. Before a sensor's first sample, t is -1.
  py::dict sensors() const {
    live();  // after close(): refused, as step is
    const dronesim::World& world = session_->world();
    py::dict out = sensor_readings(world, session_->sensors());
    if (cameras_) {
      for (const dronesim::CameraImage& img : cameras_->images())
        out[py::str(world.drone(img.drone).desc->name)][py::str(img.desc->name)] = images(img);
    }
    return out;
  }

  /// A camera's images as numpy arrays: rgb (h, w, 3) uint8, depth (h, w) float32 (m, inf beyond
  /// far), segmentation (h, w) int32; each only when it was drawn.
  static py::dict images(const dronesim::CameraImage& img) {
    py::dict d;
    d["t"] = img.t;
    d["type"] = "camera";
    const auto h = static_cast<py::ssize_t>(img.desc ? img.desc->height : img.rgb.height);
    const auto w = static_cast<py::ssize_t>(img.desc ? img.desc->width : img.rgb.width);
    if (!img.rgb.rgb.empty()) {
      py::array_t<std::uint8_t> rgb({h, w, py::ssize_t{3}});
      std::copy(img.rgb.rgb.begin(), img.rgb.rgb.end(), rgb.mutable_data());
      d["rgb"] = rgb;
    }
    if (!img.depth.empty()) {
      py::array_t<float> depth({h, w});
      std::copy(img.depth.begin(), img.depth.end(), depth.mutable_data());
      d["depth"] = depth;
    }
    if (!img.segmentation.empty()) {
      py::array_t<std::int32_t> seg({h, w});
      std::copy(img.segmentation.begin(), img.segmentation.end(), seg.mutable_data());
      d["segmentation"] = seg;
    }
    return d;
  }

  /// The scene's obstacles as they are now: [{name, shape, position, size|radius|height|file, id}].
  py::list obstacles() const {
    live();  // after close(): refused, as step is
    py::list out;
    const dronesim::World& world = session_->world();
    for (std::size_t k = 0; k < world.obstacles().size(); ++k) {
      const dronesim::ObstacleDesc& o = world.obstacles()[k];
      py::dict d;
      d["name"] = o.name;
      const char* shapes[] = {"box", "cylinder", "sphere", "mesh"};
      d["shape"] = shapes[static_cast<int>(o.shape)];
      const Eigen::Vector3d p = world.obstacle_position(k);
      d["position"] = py::make_tuple(p.x(), p.y(), p.z());
      if (o.shape == dronesim::ObstacleDesc::Shape::box) d["size"] = py::make_tuple(o.size.x(), o.size.y(), o.size.z());
      if (o.shape == dronesim::ObstacleDesc::Shape::cylinder || o.shape == dronesim::ObstacleDesc::Shape::sphere) d["radius"] = o.radius;
      if (o.shape == dronesim::ObstacleDesc::Shape::cylinder) d["height"] = o.height;
      if (o.mesh) d["file"] = o.mesh->file;
      d["id"] = o.id;
      out.append(d);
    }
    return out;
  }

  /// The obstacle named `name` (or at index `who`), ValueError otherwise.
  std::size_t obstacle_index(const py::handle& who) const {
    const auto& obstacles = session_->world().obstacles();
    if (py::isinstance<py::int_>(who)) {
      const long k = who.cast<long>();
      if (k < 0 || k >= static_cast<long>(obstacles.size())) value_error("no obstacle " + std::to_string(k));
      return static_cast<std::size_t>(k);
    }
    const std::string name = py::str(who);
    for (std::size_t k = 0; k < obstacles.size(); ++k) {
      if (obstacles[k].name == name) return k;
    }
    value_error("no obstacle named '" + name + "'");
  }

  /// Adds obstacles given as in a scene file ({name, shape, ...}, or with count: several);
  /// returns their names. Checked as the loader checks them (SceneError), names unique.
  py::list add_obstacle(const py::dict& spec) {
    live();
    const std::vector<dronesim::ObstacleDesc> found = dronesim::parse_obstacles(to_yaml(spec), "add_obstacle", scene_->file);
    for (const dronesim::ObstacleDesc& o : found) {
      for (const dronesim::ObstacleDesc& e : session_->world().obstacles()) {
        if (e.name == o.name) value_error("add_obstacle: an obstacle named '" + o.name + "' exists");
      }
    }
    py::list names;
    for (const dronesim::ObstacleDesc& o : found) {
      session_->mutable_world().add_obstacle(o);
      names.append(o.name);
    }
    return names;
  }

  void move_obstacle(const py::handle& who, const py::handle& position, const py::object& rpy) {
    live();
    const std::size_t k = obstacle_index(who);
    Eigen::Quaterniond q = session_->world().obstacles()[k].q_WO;
    if (!rpy.is_none()) {
      const Eigen::Vector3d a = vec3(rpy, "move_obstacle: rpy");
      q = Eigen::AngleAxisd(a.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(a.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(a.x(), Eigen::Vector3d::UnitX());
    }
    const Eigen::Vector3d p = vec3(position, "move_obstacle: position");
    if (p.cwiseAbs().maxCoeff() > 1e6) value_error("move_obstacle: position farther than 1e6 m from the origin");
    session_->mutable_world().move_obstacle(k, p, q);
  }

  void remove_obstacle(const py::handle& who) {
    live();
    session_->mutable_world().remove_obstacle(obstacle_index(who));
  }

  /// Drone i, which must have an external controller taking `kind` commands (ValueError otherwise).
  const dronesim::DroneRuntime& require_external(std::size_t i, dronesim::ctrl::ExternalInput kind, const std::string& what) const {
    const dronesim::DroneRuntime& d = session_->world().drone(i);
    if (!d.external || d.external->config().input != kind) {
      const std::string k = dronesim::ctrl::to_string(kind);
      value_error(what + ": drone '" + d.desc->name + "' does not take " + k +
                  " commands (give it controller: {type: external, input: " + k + "})");
    }
    return d;
  }

  /// The environments' step, in C++ so that a step costs little beyond the physics
  /// (dronesim/envs.py documents the mappings): the normalised action a (clipped to [-1, 1],
  /// shape (k,) for one drone or (N, k)) becomes, per drone,
  ///   rotors: w_i = w_hover (1 + 0.05 a_i);   ctbr: T = m g (1 + 0.5 a_0), w_d = pi a_1..3;
  ///   target: p_d = goal + reach a.
  void apply_action(const std::string& kind, const py::handle& action, const py::handle& goal, double reach) {
    live();  // after close(): refused, as step is
    const auto n = static_cast<py::ssize_t>(size());
    const bool target = kind == "target";
    if (!target && kind != "rotors" && kind != "ctbr") value_error("action type: expected rotors, ctbr or target");
    const auto a = checked(action, n, target ? 3 : 4, "action");
    const auto g = checked(goal, n, 3, "goal");
    const double gravity = scene_->world.gravity;
    const auto input = kind == "rotors" ? dronesim::ctrl::ExternalInput::rotors : dronesim::ctrl::ExternalInput::ctbr;
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double* r = a.data() + (target ? 3 : 4) * i;
      const auto clip = [](double v) { return std::min(1.0, std::max(-1.0, v)); };
      const dronesim::QuadrotorModel& m = *scene_->drones[k].model;
      if (target) {
        const double* p = g.data() + 3 * i;
        session_->submit(dronesim::cmd::SetTarget{
            k, Eigen::Vector3d(p[0] + reach * clip(r[0]), p[1] + reach * clip(r[1]), p[2] + reach * clip(r[2])), std::nullopt});
        continue;
      }
      require_external(k, input, "action");
      Eigen::Vector4d u;
      if (input == dronesim::ctrl::ExternalInput::rotors) {
        const double w_hover = m.hover_speed(gravity);
        for (int j = 0; j < 4; ++j) u[j] = w_hover * (1.0 + 0.05 * clip(r[j]));
      } else {
        u = Eigen::Vector4d(m.mass * gravity * (1.0 + 0.5 * clip(r[0])), M_PI * clip(r[1]), M_PI * clip(r[2]), M_PI * clip(r[3]));
      }
      session_->submit(dronesim::cmd::SetExternal{k, u});
    }
  }

  /// The environments' observation: per drone [p_W - goal, v_W, q_WB, w_B] as float32 (N, 13),
  /// the distances to the goals, whether any drone is out of bounds (farther than `bounds` from
  /// its start on an axis, or below `floor`), and whether any crashed.
  py::tuple observe(const py::handle& goal, const py::handle& start, double bounds, double floor) const {
    live();  // after close(): refused, as step is
    const auto n = static_cast<py::ssize_t>(size());
    const auto g = checked(goal, n, 3, "goal");
    const auto s0 = checked(start, n, 3, "start");
    py::array_t<float> obs({n, py::ssize_t{13}});
    py::array_t<double> dist(n);
    float* o = obs.mutable_data();
    double* dd = dist.mutable_data();
    bool out = false, crashed = false;
    for (py::ssize_t i = 0; i < n; ++i) {
      const dronesim::DroneRuntime& d = session_->world().drone(static_cast<std::size_t>(i));
      const dronesim::ctrl::State x = d.quad->state();
      const Eigen::Vector3d e = x.p_W - Eigen::Vector3d(g.data()[3 * i], g.data()[3 * i + 1], g.data()[3 * i + 2]);
      const Eigen::Vector3d off = x.p_W - Eigen::Vector3d(s0.data()[3 * i], s0.data()[3 * i + 1], s0.data()[3 * i + 2]);
      out = out || off.cwiseAbs().maxCoeff() > bounds || x.p_W.z() < floor;
      crashed = crashed || d.crashed;
      dd[i] = e.norm();
      float* r = o + 13 * i;
      const double q[4] = {x.q_WB.w(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z()};
      for (int j = 0; j < 3; ++j) {
        r[j] = static_cast<float>(e[j]);
        r[3 + j] = static_cast<float>(x.v_W[j]);
        r[10 + j] = static_cast<float>(x.w_B[j]);
      }
      for (int j = 0; j < 4; ++j) r[6 + j] = static_cast<float>(q[j]);
    }
    return py::make_tuple(obs, dist, out, crashed);
  }

  void set_targets(const py::handle& targets) {
    live();  // after close(): refused, as step is
    const auto a = checked(targets, static_cast<py::ssize_t>(size()), 3, "set_targets");
    for (std::size_t i = 0; i < size(); ++i) {
      const double* r = a.data() + 3 * i;
      session_->submit(dronesim::cmd::SetTarget{i, Eigen::Vector3d(r[0], r[1], r[2]), std::nullopt});
    }
  }

  void set_target(const py::handle& who, const py::handle& p, std::optional<double> yaw) {
    live();  // after close(): refused, as step is
    if (yaw && !std::isfinite(*yaw)) value_error("set_target: yaw must be finite");
    session_->submit(dronesim::cmd::SetTarget{index(who), vec3(p, "set_target"), yaw});
  }

  void set_trajectory(const py::handle& who, const py::handle& spec) {
    live();  // after close(): refused, as step is
    const std::size_t i = index(who);
    const dronesim::ctrl::State x = session_->world().drone(i).quad->state();
    // Relative to where the drone is now, starting now unless the spec gives `start`.
    auto tr = std::make_shared<const dronesim::TrajectoryDesc>(dronesim::parse_trajectory(to_yaml(spec), x.p_W, time(), "set_trajectory"));
    session_->submit(dronesim::cmd::SetTrajectory{i, tr});
  }

  /// Gains by the panel's field names without "gains." (kp=[...], i_limit=..., anti_windup=...),
  /// checked against the same ranges as the panel and scripted `set` events (engine/tunable).
  void set_gains(const py::handle& who, const py::kwargs& gains) {
    live();  // after close(): refused, as step is
    const std::size_t i = index(who);
    dronesim::ctrl::ControllerConfig c = session_->world().drone(i).controller->config();
    for (const auto& [key, value] : gains) {
      const std::string k = py::str(key);
      const std::string field = "gains." + k;
      if (!dronesim::find_field(field)) {
        std::string known;
        for (const dronesim::FieldSpec& f : dronesim::field_specs()) {
          if (f.name.rfind("gains.", 0) == 0) known += (known.empty() ? "" : ", ") + f.name.substr(6);
        }
        value_error("set_gains: unknown gain '" + k + "' (" + known + ")");
      }
      dronesim::FieldValue v;
      if (py::isinstance<py::bool_>(value)) {
        v.numbers = {value.cast<bool>() ? 1.0 : 0.0};
      } else {
        const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
        if (!a) value_error("set_gains: " + k + ": expected numbers");
        v.numbers.assign(a.data(), a.data() + a.size());
      }
      if (const std::string why = dronesim::apply_controller_field(c, field, v); !why.empty()) {
        value_error("set_gains: " + k + ": " + why);
      }
    }
    session_->submit(dronesim::cmd::SetController{i, c});
  }

  /// Commands for every drone of the given external input kind (N x 4).
  void set_external(const py::handle& u, dronesim::ctrl::ExternalInput kind, const char* what) {
    live();  // after close(): refused, as step is
    const auto a = checked(u, static_cast<py::ssize_t>(size()), 4, what);
    for (std::size_t i = 0; i < size(); ++i) {
      const dronesim::DroneRuntime& d = require_external(i, kind, what);
      const double* r = a.data() + 4 * i;
      if (kind == dronesim::ctrl::ExternalInput::rotors && (r[0] < 0 || r[1] < 0 || r[2] < 0 || r[3] < 0)) {
        value_error(std::string(what) + ": rotor speeds must not be negative (drone '" + d.desc->name + "')");
      }
      if (kind != dronesim::ctrl::ExternalInput::rotors && r[0] < 0) {
        value_error(std::string(what) + ": thrust must not be negative (drone '" + d.desc->name + "')");
      }
    }
    for (std::size_t i = 0; i < size(); ++i) {
      const double* r = a.data() + 4 * i;
      session_->submit(dronesim::cmd::SetExternal{i, Eigen::Vector4d(r[0], r[1], r[2], r[3])});
    }
  }

  void push(const py::handle& who, const py::handle& force, double duration) {
    live();  // after close(): refused, as step is
    if (!(std::isfinite(duration) && duration > 0.0)) value_error("push: duration must be a positive number of seconds");
    session_->submit(dronesim::cmd::Push{index(who), vec3(force, "push"), duration});
  }

  py::dict model(const py::handle& who) const {
    const dronesim::QuadrotorModel& m = *scene_->drones[index(who)].model;
    py::dict d;
    d["mass"] = m.mass;
    d["w_min"] = m.w_min;
    d["w_max"] = m.w_max;
    d["c_f"] = m.c_f;
    d["motor_tau"] = m.motor_tau;
    d["hover_speed"] = m.hover_speed(scene_->world.gravity);
    d["max_thrust"] = m.max_thrust();
    return d;
  }

  std::string summary_json() const { return to_json(session_->summary()).dump(); }

  /// The run so far drawn into `path` (a PNG, engine/plots.hpp), the plots.png of `dronesim run`.
  void plot(const std::string& path) const {
    live();  // after close(): refused, as step is
    const std::string why = session_->write_plots(path);
    if (!why.empty()) throw std::runtime_error("plot: " + why);
  }

  /// Ends the run: with out_dir, telemetry.csv, summary.json and plots.png are committed.
  std::string close() {
    if (!closed_) {
      final_summary_ = to_json(session_->finish(false)).dump();
      closed_ = true;
    }
    return final_summary_;
  }

  /// The scene's view (or `camera`'s), as rgb (h, w, 3) uint8; with depth or segmentation, a dict
  /// {"rgb", "depth", "segmentation"} as Simulation.sensors() gives a camera's.
  py::object render(int width, int height, const py::object& camera, bool depth, bool segmentation) {
    live();  // after close(): refused, as step is
    if (width < 16 || height < 16 || width > 8192 || height > 8192) value_error("render: size must be within 16 to 8192 pixels a side");
    dronesim::CameraDesc look = scene_->camera;
    std::optional<Eigen::Vector3d> up;
    double near = dronesim::Camera::kNear, far = dronesim::Camera::kFar;
    if (!camera.is_none()) {
      const py::dict c = camera.cast<py::dict>();
      for (const auto& [key, value] : c) {
        const std::string k = py::str(key);
        if (k == "position") {
          look.position = vec3(value, "render: camera position");
          look.mode = "fixed";
        } else if (k == "look_at") {
          look.look_at = vec3(value, "render: camera look_at");
        } else if (k == "up") {
          up = vec3(value, "render: camera up");
          if (up->norm() < 1e-9) value_error("render: up must not be zero");
        } else if (k == "fov_deg") {
          look.fov_deg = value.cast<double>();
          if (!(look.fov_deg > 1.0 && look.fov_deg < 170.0)) value_error("render: fov_deg must be between 1 and 170");
        } else if (k == "follow") {
          look.follow = scene_->drones[index(value)].name;
          look.mode = "follow";
        } else if (k == "distance") {
          look.distance = value.cast<double>();
          if (!(look.distance > 0.0 && std::isfinite(look.distance))) value_error("render: distance must be positive");
        } else if (k == "shadows" || k == "targets" || k == "trails" || k == "wind_arrow") {
          (k == "shadows"   ? look.shadows
           : k == "targets" ? look.targets
           : k == "trails"  ? look.trails
                            : look.wind_arrow) = value.cast<bool>();
        } else if (k == "near" || k == "far") {
          (k == "near" ? near : far) = value.cast<double>();
          if (!(near > 0.0 && far > near && std::isfinite(far))) value_error("render: need 0 < near < far");
        } else {
          value_error("render: unknown camera key '" + k +
                      "' (position, look_at, up, fov_deg, follow, distance, shadows, targets, trails, wind_arrow, near, far)");
        }
      }
    }
    dronesim::CameraImage image;
    {
      py::gil_scoped_release nogil;
      sized_renderer(gl_, renderer_, width, height);
      if (!depth && !segmentation && !up && near == dronesim::Camera::kNear && far == dronesim::Camera::kFar) {
        image.rgb = renderer_->render(session_->world(), look);  // with the renderer's trails
      } else {
        const dronesim::Snapshot snap = dronesim::take_snapshot(session_->world());
        const dronesim::Camera base = dronesim::Camera::from_scene(look, snap, *scene_, width, height);
        const dronesim::Camera cam(base.eye(), base.target(), up.value_or(Eigen::Vector3d::UnitZ()), base.fov_deg(), width, height, near,
                                   far);
        dronesim::RenderListOptions o;
        o.height = height;
        o.shadow_size = renderer_->options().shadow_size;
        dronesim::render_views(*renderer_, snap, cam, look, o, dronesim::ViewChannels{true, depth, segmentation}, image);
      }
    }
    if (!depth && !segmentation) {
      py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{3}});
      std::copy(image.rgb.rgb.begin(), image.rgb.rgb.end(), out.mutable_data());
      return out;
    }
    py::dict d = images(image);
    d.attr("pop")("t");
    d.attr("pop")("type");
    return d;
  }

  std::vector<std::string> messages() const { return session_->messages(); }

  dronesim::Session& session() { return *session_; }
  void live() const {
    if (closed_) throw std::runtime_error("the simulation was closed");
  }

 private:
  std::unique_ptr<dronesim::Scene> scene_;  // before the session, which points into it
  std::unique_ptr<dronesim::Session> session_;
  std::unique_ptr<dronesim::HeadlessGl> gl_;
  std::unique_ptr<dronesim::OnboardCameras> cameras_;  // after gl_, whose context it draws with
  std::unique_ptr<dronesim::Renderer> renderer_;
  bool closed_ = false;
  bool telemetry_ = false;
  std::string final_summary_;
};


/// The learning environments' batched core (engine/env_core.hpp) with numpy in and out: M worlds
/// of one scene, stepped and reset together with the GIL released.
class EnvBatch {
 public:
  EnvBatch(const std::string& scene_name, const std::string& text, std::size_t worlds, const py::dict& task, unsigned threads) {
    if (text.size() > dronesim::kMaxInputBytes) value_error("text: larger than the 16 MiB limit for scenes");
    if (worlds < 1 || worlds > 100000) value_error("num_envs: expected a whole number from 1 to 100000");
    if (threads < 1 || threads > 256) value_error("threads: expected 1 to 256");
    scene_ = std::make_unique<dronesim::Scene>(dronesim::load_scene(YAML::Load(text), scene_name));
    // The scenes' own limit, over all the worlds (each drone and its world's share of Bullet
    // take about 90 kB).
    if (worlds * scene_->drones.size() > 100000)
      value_error("num_envs: " + std::to_string(worlds) + " worlds of " + std::to_string(scene_->drones.size()) +
                  " drones is more than the 100,000 drones a simulation may hold");
    dronesim::EnvTask t = parse_task(task);
    try {
      core_ = std::make_unique<dronesim::EnvBatch>(*scene_, t, worlds, threads);
    } catch (const std::invalid_argument& e) {
      value_error(e.what());
    }
    if (dronesim::OnboardCameras::needed(*scene_)) {
      // Cameras draw with one GL context on the calling thread: the worlds are stepped there too.
      if (core_->threads() > 1) value_error("threads: camera observations need threads=1");
      gl_ = std::make_unique<dronesim::HeadlessGl>();
      for (std::size_t m = 0; m < worlds; ++m)
        cameras_.push_back(std::make_unique<dronesim::OnboardCameras>(*scene_, dronesim::OnboardCameras::Options{"", false}, false));
    }
  }

  /// Task keys that keep the sizes (spreads, randomisation, disturbances, rewards, bounds) for
  /// the resets and steps from now on.
  void configure(const py::dict& task) {
    const dronesim::EnvTask t = parse_task(task, core_->task());
    if (t.action != core_->task().action || t.observation_size() != core_->task().observation_size())
      value_error("configure: the action and the observation's parts are fixed when the environment is made");
    if (const std::string why = dronesim::check_task(t, *scene_); !why.empty()) value_error(why);
    core_->set_task(t);
  }

  static dronesim::EnvTask parse_task(const py::dict& task, dronesim::EnvTask t = {}) {
    const auto number = [](const py::handle& v, const std::string& k) {
      if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")))
        value_error(k + ": expected a number");
      const double x = v.cast<double>();
      if (!std::isfinite(x)) value_error(k + ": expected a finite number");
      return x;
    };
    const auto whole = [&](const py::handle& v, const std::string& k) {
      const double x = number(v, k);
      if (x != std::floor(x) || std::abs(x) > 1e15) value_error(k + ": expected a whole number");
      return static_cast<long>(x);
    };
    for (const auto& [key, v] : task) {
      const std::string k = py::str(key);
      if (k == "action") {
        const std::string a = py::str(v);
        const std::pair<const char*, dronesim::EnvTask::Action> kinds[] = {{"rotors", dronesim::EnvTask::Action::rotors},
                                                                          {"thrust", dronesim::EnvTask::Action::thrust},
                                                                          {"ctbr", dronesim::EnvTask::Action::ctbr},
                                                                          {"target", dronesim::EnvTask::Action::target},
                                                                          {"velocity", dronesim::EnvTask::Action::velocity}};
        bool found = false;
        for (const auto& [name, kind] : kinds) {
          if (a == name) t.action = kind, found = true;
        }
        if (!found) value_error("action: expected rotors, thrust, ctbr, target or velocity, got '" + a + "'");
      } else if (k == "autoreset") {
        const std::string a = py::str(v);
        if (a == "next_step") t.autoreset = dronesim::EnvTask::Autoreset::next_step;
        else if (a == "same_step") t.autoreset = dronesim::EnvTask::Autoreset::same_step;
        else if (a == "disabled") t.autoreset = dronesim::EnvTask::Autoreset::disabled;
        else value_error("autoreset: expected next_step, same_step or disabled");
      } else if (k == "ticks_per_step") t.ticks_per_step = whole(v, k);
      else if (k == "max_steps") t.max_steps = whole(v, k);
      else if (k == "action_history") t.action_history = static_cast<int>(whole(v, k));
      else if (k == "neighbours") t.neighbours = static_cast<int>(whole(v, k));
      else if (k == "observe_rotors") t.observe_rotors = v.cast<bool>();
      else if (k == "any_done") t.any_done = v.cast<bool>();
      else if (k == "goal_offset" || k == "goal_box") (k == "goal_offset" ? t.goal_offset : t.goal_box) = vec3(v, k.c_str());
      else if (k == "reward") {
        for (const auto& [wk, wv] : v.cast<py::dict>()) {
          const std::string n = py::str(wk);
          double* f = n == "alive"         ? &t.reward.alive
                      : n == "dist"        ? &t.reward.dist
                      : n == "dist_scale"  ? &t.reward.dist_scale
                      : n == "rates"       ? &t.reward.rates
                      : n == "rates_scale" ? &t.reward.rates_scale
                      : n == "action"      ? &t.reward.action
                      : n == "progress"    ? &t.reward.progress
                      : n == "goal"        ? &t.reward.goal
                      : n == "goal_radius" ? &t.reward.goal_radius
                      : n == "crash"       ? &t.reward.crash
                      : n == "collision"   ? &t.reward.collision
                                           : nullptr;
          if (!f) value_error("reward: unknown weight '" + n + "' (alive, dist, dist_scale, rates, rates_scale, action, progress, goal, goal_radius, crash, collision)");
          *f = number(wv, "reward." + n);
        }
      } else {
        double* f = k == "bounds"               ? &t.bounds
                    : k == "floor"              ? &t.floor
                    : k == "reach"              ? &t.reach
                    : k == "max_speed"          ? &t.max_speed
                    : k == "start_position"     ? &t.start_position
                    : k == "start_velocity"     ? &t.start_velocity
                    : k == "start_attitude"     ? &t.start_attitude
                    : k == "start_rates"        ? &t.start_rates
                    : k == "mass"               ? &t.mass
                    : k == "inertia"            ? &t.inertia
                    : k == "thrust_coefficient" ? &t.thrust_coefficient
                    : k == "torque_coefficient" ? &t.torque_coefficient
                    : k == "motor_tau"          ? &t.motor_tau
                    : k == "drag"               ? &t.drag
                    : k == "wind"               ? &t.wind
                    : k == "push_probability"   ? &t.push_probability
                    : k == "push_force"         ? &t.push_force
                    : k == "push_duration"      ? &t.push_duration
                                                : nullptr;
        if (!f) value_error("task: unknown key '" + k + "'");
        *f = number(v, k);
      }
    }
    return t;
  }

  py::array obs_array(const std::vector<float>& v) const {
    const auto M = static_cast<py::ssize_t>(core_->worlds()), N = static_cast<py::ssize_t>(core_->drones()),
               D = static_cast<py::ssize_t>(core_->task().observation_size());
    return py::array_t<float>({M, N, D}, v.data());
  }
  template <typename T, typename Out = T>
  py::array per_drone(const std::vector<T>& v) const {
    const auto M = static_cast<py::ssize_t>(core_->worlds()), N = static_cast<py::ssize_t>(core_->drones());
    py::array_t<Out> a({M, N});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  }
  template <typename T, typename Out = T>
  py::array per_world(const std::vector<T>& v) const {
    py::array_t<Out> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
  }

  /// Resets the worlds in `mask` (None: all), world m from seeds[m] when it is not None.
  py::array reset(const py::object& seeds, const py::object& mask) {
    const std::size_t M = core_->worlds();
    std::vector<char> m, has(M, 0);
    std::vector<std::uint64_t> s(M, 0);
    if (!mask.is_none()) {
      const auto a = py::array_t<bool, py::array::c_style | py::array::forcecast>::ensure(mask);
      if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != M) value_error("reset: mask must have one entry per world");
      m.assign(a.data(), a.data() + M);
    }
    if (!seeds.is_none()) {
      const py::list l = seeds.cast<py::list>();
      if (l.size() != M) value_error("reset: seeds must have one entry per world");
      for (std::size_t k = 0; k < M; ++k) {
        if (l[k].is_none()) continue;
        if (py::isinstance<py::bool_>(l[k]) || !py::isinstance<py::int_>(l[k])) value_error("seed: must be a whole number from 0 to 2^64-1");
        try {
          s[k] = l[k].cast<std::uint64_t>();
        } catch (const py::cast_error&) {
          value_error("seed: must be a whole number from 0 to 2^64-1");
        }
        has[k] = 1;
      }
    }
    {
      py::gil_scoped_release nogil;
      core_->reset(m, s, has);
    }
    for (std::size_t k = 0; k < cameras_.size(); ++k) {
      if (m.empty() || m[k]) cameras_[k]->restart(core_->world(k));
    }
    sample_cameras();
    return obs_array(core_->obs);
  }

  void sample_cameras() {
    for (std::size_t k = 0; k < cameras_.size(); ++k) cameras_[k]->sample(core_->world(k));
  }

  /// One step of every world: actions (M, N, k) float32 (finite; clipped to [-1, 1] in C++).
  /// Returns obs (M, N, D), reward (M, N), terminated (M, N), truncated (M, N), and per world
  /// terminated, truncated and whether this call reset it (next-step autoreset).
  py::tuple step(const py::handle& actions) {
    const auto M = static_cast<py::ssize_t>(core_->worlds()), N = static_cast<py::ssize_t>(core_->drones()),
               k = static_cast<py::ssize_t>(core_->task().action_size());
    py::array_t<float, py::array::c_style | py::array::forcecast> a;
    try {
      a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(actions);
    } catch (const py::error_already_set&) {
      a = {};
    }
    if (!a) value_error("actions: expected an array of numbers");
    if (a.size() != M * N * k || (a.ndim() == 3 && (a.shape(0) != M || a.shape(1) != N || a.shape(2) != k))) {
      std::string got = "(";
      for (py::ssize_t j = 0; j < a.ndim(); ++j) got += (j ? ", " : "") + std::to_string(a.shape(j));
      value_error("actions: expected shape (" + std::to_string(M) + ", " + std::to_string(N) + ", " + std::to_string(k) + "), got " + got +
                  (a.ndim() == 1 ? ",)" : ")"));
    }
    const float* p = a.data();
    for (py::ssize_t j = 0; j < a.size(); ++j) {
      if (!std::isfinite(p[j])) value_error("actions: values must be finite (NaN or infinity at index " + std::to_string(j) + ")");
    }
    {
      py::gil_scoped_release nogil;
      try {
        core_->step(p);
      } catch (const std::logic_error& e) {
        py::gil_scoped_acquire gil;
        throw std::runtime_error(e.what());
      }
    }
    sample_cameras();
    return py::make_tuple(obs_array(core_->obs), per_drone(core_->reward), per_drone<char, bool>(core_->terminated),
                          per_drone<char, bool>(core_->truncated), per_world<char, bool>(core_->world_terminated),
                          per_world<char, bool>(core_->world_truncated), per_world<char, bool>(core_->was_reset));
  }

  /// The step's details: distance, crashed, out_of_bounds, hit_obstacle, active (M, N); time,
  /// steps, episode_return (M); final_obs (M, N, D) with same-step autoreset.
  py::dict details() const {
    py::dict d;
    d["distance"] = per_drone(core_->distance);
    d["crashed"] = per_drone<char, bool>(core_->crashed);
    d["out_of_bounds"] = per_drone<char, bool>(core_->out_of_bounds);
    d["hit_obstacle"] = per_drone<char, bool>(core_->hit_obstacle);
    d["active"] = per_drone<char, bool>(core_->active);
    d["time"] = per_world(core_->time);
    d["steps"] = per_world(core_->steps);
    d["episode_return"] = per_world(core_->episode_return);
    if (core_->task().autoreset == dronesim::EnvTask::Autoreset::same_step) d["final_obs"] = obs_array(core_->final_obs);
    return d;
  }

  std::size_t world_index(long m) const {
    if (m < 0 || static_cast<std::size_t>(m) >= core_->worlds()) value_error("world " + std::to_string(m) + " out of range");
    return static_cast<std::size_t>(m);
  }

  /// World m's drones (drone_states) and their goals (N, 3), with the episode's time.
  py::dict state(long mi) const {
    const std::size_t m = world_index(mi);
    const dronesim::World& w = core_->world(m);
    py::dict d = drone_states(w);
    py::array_t<double> goal({static_cast<py::ssize_t>(w.size()), py::ssize_t{3}});
    for (std::size_t i = 0; i < w.size(); ++i) {
      for (int j = 0; j < 3; ++j) goal.mutable_at(static_cast<py::ssize_t>(i), j) = core_->goal(m, i)[j];
    }
    d["goal"] = goal;
    d["time"] = w.time();
    return d;
  }

  /// World m's sensors (as Simulation.sensors()), cameras included.
  py::dict sensors(long mi) const {
    const std::size_t m = world_index(mi);
    const dronesim::World& w = core_->world(m);
    py::dict out = sensor_readings(w, core_->sensors(m));
    if (!cameras_.empty()) {
      for (const dronesim::CameraImage& img : cameras_[m]->images())
        out[py::str(w.drone(img.drone).desc->name)][py::str(img.desc->name)] = Simulation::images(img);
    }
    return out;
  }

  /// Drone i's parameters in world m: the plant it flies with ("nominal": the scene's model).
  py::dict plant(long mi, std::size_t i, bool nominal) const {
    const std::size_t m = world_index(mi);
    if (i >= core_->drones()) value_error("drone " + std::to_string(i) + " out of range");
    const dronesim::QuadrotorModel& p = nominal ? *scene_->drones[i].model : core_->plant(m, i);
    py::dict d;
    d["mass"] = p.mass;
    d["inertia"] = py::make_tuple(p.inertia.x(), p.inertia.y(), p.inertia.z());
    d["c_f"] = p.c_f;
    d["c_d"] = p.c_d;
    d["motor_tau"] = p.motor_tau;
    d["drag_linear"] = py::make_tuple(p.drag_linear.x(), p.drag_linear.y(), p.drag_linear.z());
    d["w_min"] = p.w_min;
    d["w_max"] = p.w_max;
    d["hover_speed"] = p.hover_speed(scene_->world.gravity);
    d["wind"] = py::make_tuple(core_->world(m).wind_desc().velocity.x(), core_->world(m).wind_desc().velocity.y(),
                               core_->world(m).wind_desc().velocity.z());
    return d;
  }

  void set_goals(long mi, const py::handle& goals) {
    const std::size_t m = world_index(mi);
    const auto g = checked(goals, static_cast<py::ssize_t>(core_->drones()), 3, "goals");
    for (std::size_t i = 0; i < core_->drones(); ++i) core_->set_goal(m, i, Eigen::Vector3d(g.data()[3 * i], g.data()[3 * i + 1], g.data()[3 * i + 2]));
  }

  /// Obstacle k of world m to `position` (a new layout at reset: ForestEnv).
  void move_obstacle(long mi, std::size_t k, const py::handle& position) {
    const std::size_t m = world_index(mi);
    dronesim::World& w = core_->mutable_world(m);
    if (k >= w.obstacles().size()) value_error("no obstacle " + std::to_string(k));
    const Eigen::Vector3d p = vec3(position, "move_obstacle: position");
    w.move_obstacle(k, p, w.obstacles()[k].q_WO);
  }

  /// World m drawn from the scene's camera (or following drone `follow`), (h, w, 3) uint8.
  py::array render(long mi, int width, int height, int follow) {
    const std::size_t m = world_index(mi);
    if (width < 16 || height < 16 || width > 8192 || height > 8192) value_error("render: size must be within 16 to 8192 pixels a side");
    dronesim::CameraDesc look = scene_->camera;
    if (follow >= 0 && static_cast<std::size_t>(follow) < core_->drones()) {
      look.follow = scene_->drones[static_cast<std::size_t>(follow)].name;
      look.mode = "follow";
    }
    dronesim::Image image;
    {
      py::gil_scoped_release nogil;
      sized_renderer(gl_, renderer_, width, height);
      image = renderer_->render(core_->world(m), look);
    }
    py::array_t<std::uint8_t> out({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{3}});
    std::copy(image.rgb.begin(), image.rgb.end(), out.mutable_data());
    return out;
  }

  const dronesim::Scene& scene() const { return *scene_; }
  dronesim::EnvBatch& core() { return *core_; }
  const dronesim::EnvBatch& core_ref() const { return *core_; }

 private:
  std::unique_ptr<dronesim::Scene> scene_;
  std::unique_ptr<dronesim::EnvBatch> core_;
  std::unique_ptr<dronesim::HeadlessGl> gl_;
  std::vector<std::unique_ptr<dronesim::OnboardCameras>> cameras_;  // after gl_, whose context they draw with
  std::unique_ptr<dronesim::Renderer> renderer_;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "dronesim's compiled core; use the dronesim package (import dronesim)";
  m.attr("source_root") = DRONESIM_SOURCE_ROOT;  // scenes/ and assets/ of the tree it was built from

  g_scene_error = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "dronesim.SceneError",
      "Bad scene or override: the same facts as the command line's FILE:LINE:COL: FIELD: message (attributes file, "
      "line, column, field, message).",
      PyExc_ValueError, nullptr));
  m.attr("SceneError") = g_scene_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = g_scene_error(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("field") = e.field();
      err.attr("message") = e.message();
      PyErr_SetObject(g_scene_error.ptr(), err.ptr());
    } catch (const YAML::Exception& e) {
      py::object err = g_scene_error(std::string("<text>: ") + e.what());
      err.attr("file") = "<text>";
      err.attr("line") = e.mark.line + 1;
      err.attr("column") = e.mark.column + 1;
      err.attr("field") = "yaml";
      err.attr("message") = e.msg;
      PyErr_SetObject(g_scene_error.ptr(), err.ptr());
    }
  });

  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const std::string&, std::optional<std::uint64_t>, const py::dict&, const std::string&, const std::string&, double, double,
                    double>(),
           py::arg("scene"), py::arg("seed") = py::none(), py::arg("overrides") = py::dict(), py::arg("out_dir") = "", py::arg("text") = "",
           py::arg("max_work") = dronesim::RunBudget{}.max_work, py::arg("max_memory") = dronesim::RunBudget{}.max_memory,
           py::arg("max_output") = dronesim::RunBudget{}.max_output)
      .def_property_readonly("size", &Simulation::size)
      .def_property_readonly("time", &Simulation::time)
      .def_property_readonly("ticks", &Simulation::ticks)
      .def_property_readonly("dt", &Simulation::dt)
      .def_property_readonly("seed", &Simulation::seed)
      .def_property_readonly("physics_hz", [](const Simulation& s) { return s.scene().world.physics_hz; })
      .def_property_readonly("duration", [](const Simulation& s) { return s.scene().duration; })
      .def_property_readonly("drone_names", &Simulation::names)
      .def_property_readonly("scripted_inputs", [](const Simulation& s) { return s.scene().inputs.size(); })
      .def("index", [](const Simulation& s, const py::handle& who) { return s.index(who); })
      .def("step", &Simulation::step, py::arg("n") = 1)
      .def("run_until", &Simulation::run_until, py::arg("t"))
      .def("state", &Simulation::state)
      .def("apply_action", &Simulation::apply_action)
      .def("observe", &Simulation::observe)
      .def("set_targets", &Simulation::set_targets)
      .def("set_target", &Simulation::set_target, py::arg("drone"), py::arg("position"), py::arg("yaw") = py::none())
      .def("set_trajectory", &Simulation::set_trajectory, py::arg("drone"), py::arg("trajectory"))
      .def("set_gains", &Simulation::set_gains, py::arg("drone"))
      .def("set_rotor_commands",
           [](Simulation& s, const py::handle& u) { s.set_external(u, dronesim::ctrl::ExternalInput::rotors, "set_rotor_commands"); })
      .def("set_wrench", [](Simulation& s, const py::handle& u) { s.set_external(u, dronesim::ctrl::ExternalInput::wrench, "set_wrench"); })
      .def("set_ctbr", [](Simulation& s, const py::handle& u) { s.set_external(u, dronesim::ctrl::ExternalInput::ctbr, "set_ctbr"); })
      .def("push", &Simulation::push, py::arg("drone"), py::arg("force"), py::arg("duration"))
      .def("model", &Simulation::model, py::arg("drone") = 0)
      .def("summary_json", &Simulation::summary_json)
      .def("sensors", &Simulation::sensors)
      .def("obstacles", &Simulation::obstacles)
      .def("add_obstacle", &Simulation::add_obstacle, py::arg("spec"))
      .def("move_obstacle", &Simulation::move_obstacle, py::arg("obstacle"), py::arg("position"), py::arg("rpy") = py::none())
      .def("remove_obstacle", &Simulation::remove_obstacle, py::arg("obstacle"))
      .def("close", &Simulation::close)
      .def("plot", &Simulation::plot, py::arg("path"))
      .def("render", &Simulation::render, py::arg("width"), py::arg("height"), py::arg("camera") = py::none(), py::arg("depth") = false,
           py::arg("segmentation") = false)
      .def_property_readonly("messages", &Simulation::messages);


  py::class_<EnvBatch>(m, "EnvBatch")
      .def(py::init<const std::string&, const std::string&, std::size_t, const py::dict&, unsigned>(), py::arg("scene_name"),
           py::arg("text"), py::arg("num_envs"), py::arg("task"), py::arg("threads") = 1)
      .def_property_readonly("num_envs", [](EnvBatch& e) { return e.core().worlds(); })
      .def_property_readonly("num_drones", [](EnvBatch& e) { return e.core().drones(); })
      .def_property_readonly("observation_size", [](EnvBatch& e) { return e.core().task().observation_size(); })
      .def_property_readonly("action_size", [](EnvBatch& e) { return e.core().task().action_size(); })
      .def_property_readonly("threads", [](EnvBatch& e) { return e.core().threads(); })
      .def_property_readonly("drone_names",
                             [](EnvBatch& e) {
                               std::vector<std::string> n;
                               for (const auto& d : e.scene().drones) n.push_back(d.name);
                               return n;
                             })
      .def("reset", &EnvBatch::reset, py::arg("seeds") = py::none(), py::arg("mask") = py::none())
      .def("step", &EnvBatch::step, py::arg("actions"))
      .def("details", &EnvBatch::details)
      .def("configure", &EnvBatch::configure, py::arg("task"))
      .def("observation", [](const EnvBatch& e) { return e.obs_array(e.core_ref().obs); })
      .def("state", &EnvBatch::state, py::arg("world"))
      .def("sensors", &EnvBatch::sensors, py::arg("world"))
      .def("plant", &EnvBatch::plant, py::arg("world"), py::arg("drone") = 0, py::arg("nominal") = false)
      .def("set_goals", &EnvBatch::set_goals, py::arg("world"), py::arg("goals"))
      .def("move_obstacle", &EnvBatch::move_obstacle, py::arg("world"), py::arg("obstacle"), py::arg("position"))
      .def("render", &EnvBatch::render, py::arg("world"), py::arg("width"), py::arg("height"), py::arg("follow") = -1);

  // The floor the environments' benchmark compares with (bench/bench_envs.py): `steps` raw
  // Bullet steps of one bare box (the Crazyflie's mass and inertia, the simulator's ground slab)
  // with four applied forces each, at dt; the wall seconds they took.
  m.def("_raw_bullet_seconds", [](long steps, double dt) {
    py::gil_scoped_release nogil;
    btDefaultCollisionConfiguration config;
    btCollisionDispatcher dispatcher(&config);
    btDbvtBroadphase broadphase;
    btSequentialImpulseConstraintSolver solver;
    btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
    world.setGravity(btVector3(0, 0, -9.81));
    btBoxShape ground_shape(btVector3(2000, 2000, 1));
    btRigidBody::btRigidBodyConstructionInfo ground_info(0, nullptr, &ground_shape);
    ground_info.m_startWorldTransform.setOrigin(btVector3(0, 0, -1));
    btRigidBody ground(ground_info);
    world.addRigidBody(&ground);
    btBoxShape shape(btVector3(0.05, 0.05, 0.015));
    btRigidBody::btRigidBodyConstructionInfo info(0.027, nullptr, &shape, btVector3(1.4e-5, 1.4e-5, 2.2e-5));
    info.m_startWorldTransform.setOrigin(btVector3(0, 0, 1));
    btRigidBody body(info);
    body.setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(&body);
    static const btVector3 arms[4] = {{-0.03, 0, 0}, {0, -0.03, 0}, {0.03, 0, 0}, {0, 0.03, 0}};
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      const btMatrix3x3& R = body.getWorldTransform().getBasis();
      const btVector3 up = R.getColumn(2) * (0.027 * 9.81 / 4.0);
      for (const btVector3& a : arms) body.applyForce(up, R * a);
      world.stepSimulation(dt, 0);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    world.removeRigidBody(&body);
    world.removeRigidBody(&ground);
    return seconds;
  });

  // Steps M independent simulations n ticks each in one call, the GIL released throughout.
  m.def("step_many", [](const std::vector<Simulation*>& sims, long n) {
    if (n < 0) value_error("step_many: n must not be negative");
    for (Simulation* s : sims) {
      if (!s) value_error("step_many: None in the list");
      s->live();
      s->within_budget("step_many", static_cast<double>(n));
    }
    py::gil_scoped_release nogil;
    long taken = 0;
    for (Simulation* s : sims) {
      for (long k = 0; k < n; ++k) {
        s->session().step();
        if ((++taken & Simulation::kSignalEvery) == Simulation::kSignalEvery) Simulation::check_signals();
      }
    }
  });
}
