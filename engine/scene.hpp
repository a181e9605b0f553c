// Scene description: what a scene file says, validated and immutable once loaded.
// Format: scenes/README.md. Units SI; angles in rad; attitude quaternions (w, x, y, z).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

#include "controllers/lqr.hpp"
#include "controllers/trajectory.hpp"
#include "drones/model.hpp"
#include "drones/quadrotor.hpp"
#include "engine/downwash.hpp"
#include "engine/input.hpp"
#include "engine/mesh.hpp"
#include "drones/sensor_desc.hpp"

namespace dronesim {

/// MIL-F-8785C low-altitude Dryden turbulence (engine/dryden.hpp), per drone.
struct DrydenDesc {
  bool enabled = false;
  double w20 = 0.0;       ///< wind speed at 20 ft, m/s (light 15 kt, moderate 30 kt, severe 45 kt)
  std::string intensity;  ///< light | moderate | severe, or "" when w20 was given
};

struct WindDesc {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< steady wind, m/s, world frame
  double turbulence = 0.0;                             ///< std. dev. of the gust component per axis, m/s (0: none)
  double turbulence_tau = 1.0;                         ///< correlation time of the gusts (Ornstein-Uhlenbeck), s
  DrydenDesc dryden;                                   ///< instead of the Ornstein-Uhlenbeck gusts
};

struct WorldDesc {
  double physics_hz = 1000.0;              ///< fixed physics rate, Hz
  double gravity = ctrl::kDefaultGravity;  ///< m/s^2 along -z
  bool ground = true;                      ///< static ground plane at z = 0
  WindDesc wind;
  double log_hz = 100.0;     ///< telemetry rate, Hz (an integer divisor of physics_hz)
  double crash_speed = 3.0;  ///< ground impact speed above which a drone counts as crashed, m/s
  DownwashDesc downwash;     ///< wakes of drones above (off by default)
};

/// A trajectory to fly (scenes/README.md "Trajectories"): its shape, when it starts, whether it
/// repeats, and whether its velocity, acceleration and jerk are fed forward (else only the
/// position is followed).
struct TrajectoryDesc {
  std::shared_ptr<const ctrl::Trajectory> shape;
  double start = 0.0;  ///< s of world time
  bool loop = false;
  bool feedforward = true;
  double ramp = 0.0;          ///< s: eased in from rest over this long (ctrl::TimedTrajectory)
  std::optional<double> yaw;  ///< heading while on it (default: unchanged)
};

struct DroneDesc {
  std::string name;
  std::shared_ptr<const QuadrotorModel> model;  ///< shared by all drones of one model
  /// The model's visual meshes, loaded (null or empty: the built-in airframe is drawn).
  std::shared_ptr<const std::vector<DroneVisual>> visuals;
  InitialState init;
  ctrl::ControllerConfig controller;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();        ///< initial position setpoint, m
  double yaw = 0.0;                                        ///< heading setpoint, rad
  Eigen::Vector3d color = Eigen::Vector3d(0.9, 0.3, 0.2);  ///< RGB in [0, 1], for rendering
  bool ground_effect = false;                              ///< thrust gain near the ground (default: the model's)
  /// LQR drones: the hover design for `controller`, solved once per model and weights by the
  /// loader (which must check it exists) and reused by the World.
  std::shared_ptr<const ctrl::LqrDesign> lqr_design;
  std::optional<TrajectoryDesc> trajectory;  ///< flown from its start instead of `target`
  std::vector<SensorDesc> sensors;           ///< its own, then its model's defaults
};

/// A static (or, with a trajectory, kinematic) body in the world (scenes/README.md "Obstacles").
struct ObstacleDesc {
  enum class Shape { box, cylinder, sphere, mesh };
  std::string name;
  Shape shape = Shape::box;
  Eigen::Vector3d size = Eigen::Vector3d::Ones();            ///< box: full side lengths, m
  double radius = 0.5;                                       ///< cylinder, sphere, m
  double height = 1.0;                                       ///< cylinder (along its z), m
  std::shared_ptr<const TriangleMesh> mesh;                  ///< mesh: its triangles, already scaled
  Eigen::Vector3d position = Eigen::Vector3d::Zero();        ///< the shape's centre (mesh: its origin), m
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();  ///< attitude
  Eigen::Vector3d color = Eigen::Vector3d(0.6, 0.6, 0.65);   ///< RGB in [0, 1]
  std::optional<TrajectoryDesc> trajectory;                  ///< moves its centre (kinematic); attitude kept
  int id = 0;  ///< segmentation id (Scene::obstacle_id; one added at run time: after the drones')
  /// The radius of a sphere about `position` holding the whole shape, m.
  double bounding_radius() const;
};

struct EventDesc {
  enum class Kind { push, target, trajectory, wind, fault };
  double t = 0.0;  ///< s
  long tick = 0;   ///< physics tick at which it fires: round(t * physics_hz)
  int drone = 0;   ///< index into Scene::drones
  Kind kind = Kind::push;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< push: world-frame force, N
  double duration = 0.0;                             ///< push: s
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< target: new position setpoint, m
  std::optional<double> yaw;                         ///< target: new heading, rad
  std::shared_ptr<const TrajectoryDesc> trajectory;  ///< trajectory: flown from t on
  WindDesc wind;                                     ///< wind: the world's wind from t on
  /// wind: a front (zero: everywhere at once). The new wind reaches a point p once
  /// front_direction . p <= front_from + front_speed (time - t); ahead of it the old steady wind.
  Eigen::Vector3d front_direction = Eigen::Vector3d::Zero();
  double front_speed = 0.0;    ///< m/s
  double front_from = 0.0;     ///< m, along front_direction, at time t
  int rotor = 0;               ///< fault: which rotor, 0-3
  double thrust_factor = 0.0;  ///< fault: share of thrust left, [0, 1]
  double stuck_speed = -1.0;   ///< fault: stuck at this speed, rad/s (-1: not stuck)
};

/// A generated group: its drones (indices into Scene::drones) and where its layout is centred.
struct GroupDesc {
  std::string name;
  std::vector<int> members;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< layout centre plus altitude, m
  std::vector<Eigen::Vector3d> slots;                ///< the layout's slots, in member order, m (as loaded)
};

struct CameraDesc {
  std::string mode = "fixed";                             ///< fixed | follow | orbit
  Eigen::Vector3d position = Eigen::Vector3d(-4, -4, 3);  ///< eye, m (fixed)
  Eigen::Vector3d look_at = Eigen::Vector3d(0, 0, 1.5);   ///< m (fixed, orbit centre)
  std::string follow;                                     ///< drone name (follow)
  double distance = 3.0;                                  ///< m (follow, orbit)
  double fov_deg = 60.0;                                  ///< vertical field of view
  double orbit_period = 20.0;                             ///< s per turn (orbit)
  bool shadows = true;                                    ///< drone shadows on the ground
  bool targets = true;                                    ///< orange star at each setpoint
  bool trails = false;                                    ///< recent positions as lines
  double trail_seconds = 3.0;                             ///< trail length, s
  bool wind_arrow = true;                                 ///< an arrow along the wind, when there is wind
};

struct Scene {
  std::string name;
  std::string file;
  int drones_line = 1, drones_col = 1;  ///< where the drones are listed (for errors about them all)
  double duration = 10.0;               ///< s
  std::uint64_t seed = 0;               ///< random seed (turbulence)
  WorldDesc world;
  std::vector<DroneDesc> drones;
  std::vector<ObstacleDesc> obstacles;
  std::vector<EventDesc> events;  ///< sorted by tick, stable
  std::vector<GroupDesc> groups;
  std::vector<InputEvent> inputs;  ///< scripted input (click, key, set, select), sorted by tick
  CameraDesc camera;

  int drone_index(const std::string& drone_name) const;  ///< -1 if absent
  /// Segmentation ids (cameras/ids.json): 0 sky, 1 ground, 2.. obstacles in order, then drones.
  int obstacle_id(std::size_t obstacle) const { return 2 + static_cast<int>(obstacle); }
  int drone_id(std::size_t drone) const { return 2 + static_cast<int>(obstacles.size() + drone); }
};

/// Runs longer than this many physics ticks are refused (float-to-integer conversions stay exact).
inline constexpr double kMaxTicks = 1e12;
/// Scenes with more drones than this are refused, up front (groups make large ones one line
/// long): loading takes about 0.1 ms a drone, so 1e5 load in about 10 s (1e6 took 34 s and then
/// failed the default memory budget, 4.3 GB at 16 kB a drone).
inline constexpr std::size_t kMaxDrones = 100000;

/// Loads and validates a scene; throws InputError (FILE:LINE:COL: FIELD: message).
Scene load_scene(const std::string& path);
/// The same for a document already parsed (e.g. a file with overrides applied: `dronesim sweep`,
/// the Python module); `path` names it in messages and models are found relative to it.
Scene load_scene(const YAML::Node& root, const std::string& path);

/// A trajectory in the scene format (scenes/README.md "Trajectories"), relative to `origin`,
/// starting at `t0` unless it says otherwise; `where` names it in errors. Throws InputError.
TrajectoryDesc parse_trajectory(const YAML::Node& node, const Eigen::Vector3d& origin, double t0, const std::string& where);

/// One `obstacles:` entry (with `count`, several), checked as in a scene file; `where` names it
/// in errors, `scene_file` finds its mesh. Ids are left 0. Throws InputError.
std::vector<ObstacleDesc> parse_obstacles(const YAML::Node& entry, const std::string& where, const std::string& scene_file);

/// The model file for `model`: a path (ending in .yaml or holding a '/') relative to the scene
/// file's folder, or a name looked up as assets/drones/NAME.yaml (config/assets.hpp).
std::string find_model_file(const std::string& model, const std::string& scene_file);

}  // namespace dronesim
