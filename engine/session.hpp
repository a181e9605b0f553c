// A steppable simulation session: the one loop behind `run`, `gui`, scripted input and replay.
// It owns the World, the telemetry recorder, the traces behind the end-of-run metrics and the
// frame sinks. Commands (set target, waypoint, controller, wind, push, pause, step, reset) are
// queued and applied in order at the next tick boundary, so a person's click, a scripted event
// and a replayed recording change the simulation at the same tick and replay bit-identically.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "controllers/metrics.hpp"
#include "engine/plots.hpp"
#include "engine/separation.hpp"
#include "engine/sensors.hpp"
#include "engine/scene.hpp"
#include "engine/world.hpp"

namespace dronesim {

class TelemetryWriter;

namespace cmd {
struct SetTarget {
  std::size_t drone = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m
  std::optional<double> yaw;                      ///< rad
};
struct AppendWaypoint {
  std::size_t drone = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m
};
struct SetController {
  std::size_t drone = 0;
  ctrl::ControllerConfig config;
};
struct SetWind {
  WindDesc wind;
};
struct Push {
  std::size_t drone = 0;
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  ///< N
  double duration = 0.1;                              ///< s
};
/// The next command of an external controller (rotors, wrench or CTBR; World::set_external_command).
struct SetExternal {
  std::size_t drone = 0;
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
};
struct SetTrajectory {
  std::size_t drone = 0;
  std::shared_ptr<const TrajectoryDesc> trajectory;
};
struct Pause {
  bool paused = true;
};
struct SingleStep {};  ///< one tick while paused
struct Reset {};       ///< back to the scene's start, keeping the controllers' configurations
}  // namespace cmd

using Command = std::variant<cmd::SetTarget, cmd::AppendWaypoint, cmd::SetController, cmd::SetWind, cmd::Push, cmd::SetExternal,
                             cmd::SetTrajectory, cmd::Pause, cmd::SingleStep, cmd::Reset>;

class Session;

/// Receives the world at each frame time (rendering lives outside the engine library).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void frame(const Session& session, long index) = 0;
  virtual void finish() = 0;  ///< after the last frame of a complete run
};

/// Called at every tick boundary, before the pending commands are applied: scripted input and
/// replayed recordings submit their commands here.
class TickListener {
 public:
  virtual ~TickListener() = default;
  virtual void before_tick(Session& session) = 0;
  /// True while this listener still has input to deliver at a later tick.
  virtual bool has_pending_input() const { return false; }
};

/// Sees the world after every physics tick (and at the start, and after a reset): the onboard
/// cameras (render/onboard.hpp), which live outside the engine because they need GL.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void after_tick(const Session& session) = 0;
  /// A reset: the run starts again (files too).
  virtual void restart(const Session& session) = 0;
  /// The run ends complete: files into place. Throws std::runtime_error on I/O failure.
  virtual void commit() = 0;
};

struct SessionOptions {
  std::optional<std::uint64_t> seed;  ///< overrides the scene's
  std::string out_dir;                ///< where telemetry.csv and summary.json go ("" = none)
  bool plots = true;                  ///< with out_dir: plots.png too (engine/plots.hpp)
};

struct DroneSummary {
  std::string name;
  std::string model;
  std::string controller;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  ctrl::TrackingMetrics tracking;
  ctrl::StepMetrics step;
  double step_time_s = 0.0;  ///< when the reference last changed
  bool crashed = false;
  std::string crash_reason;
  double crash_time_s = -1.0;
  int collisions = 0;
  int obstacle_collisions = 0;
  std::string first_obstacle;  ///< "" when it hit none
  double first_obstacle_time_s = -1.0;
  double state_cost = 0.0;    ///< LQR only: integral of x^T Q x
  double control_cost = 0.0;  ///< LQR only: integral of u^T R u
};

/// The swarm as a whole (summary.json "swarm").
struct SwarmSummary {
  bool separation_found = false;  ///< false: no two drones came within SeparationTracker::kNearby (large swarms)
  double min_separation_m = 0.0;  ///< closest approach of two drone centres, at the log rate
  std::string closest_a, closest_b;
  double closest_at_s = 0.0;
  int collisions = 0;  ///< drone-drone contacts
  double worst_final_error_m = 0.0;
  std::string worst_drone;
  std::vector<std::string> crashed;
};

struct RunSummary {
  std::string scene;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  double physics_hz = 0.0;
  std::uint64_t seed = 0;
  bool interrupted = false;  ///< stopped by a signal before the end
  std::vector<DroneSummary> drones;
  SwarmSummary swarm;
};

nlohmann::json to_json(const RunSummary& summary);

class Session {
 public:
  /// Opens the telemetry file when options.out_dir is set. Throws std::runtime_error on I/O.
  Session(const Scene& scene, const SessionOptions& options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Queues a command for the next tick boundary.
  void submit(Command command);
  /// One tick boundary: listeners, then pending commands, then (unless paused) one physics
  /// tick with its logging and frames. Returns whether the world advanced.
  bool step();
  /// Steps until the world's time reaches t (or it is paused); returns the ticks taken.
  long step_until(double t);

  void add_listener(TickListener* listener) { listeners_.push_back(listener); }
  /// It sees the world now (the start) and after every tick from here on.
  void add_observer(TickObserver* observer);
  /// Ticks per telemetry sample (physics_hz / log_hz).
  long log_every() const { return log_every_; }
  /// Frame k is taken at the tick nearest k / fps of session time (counted across resets).
  void add_frame_sink(FrameSink* sink, double fps);

  const World& world() const { return *world_; }
  /// Between ticks only (the Python module's obstacle edits): the world itself.
  World& mutable_world() { return *world_; }
  const Scene& scene() const { return *scene_; }
  std::uint64_t seed() const { return seed_; }
  bool paused() const { return paused_; }
  /// Ticks taken since the session began (not reset by Reset): the clock recordings use.
  long ticks() const { return ticks_; }
  /// True when a listener still has input to deliver later.
  bool input_pending() const;
  /// The end-of-run metrics so far, fed at the log rate (bounded memory however long the run).
  const ctrl::MetricsAccumulator& metrics(std::size_t drone) const { return metrics_[drone]; }
  /// The ray-cast sensors and IMUs (null when no drone has one).
  const SensorSystem* sensors() const { return sensors_.get(); }
  /// Messages from commands the world refused (e.g. an LQR design with no solution), oldest first.
  const std::vector<std::string>& messages() const { return messages_; }
  /// Draws the run so far (engine/plots.hpp) into `path` (through path + ".tmp", renamed);
  /// returns "" or why nothing was drawn.
  std::string write_plots(const std::string& path) const;

  /// Wall-clock seconds since the session began.
  double wall_seconds() const;
  /// Metrics so far (wall_time_s is the time since the session began).
  RunSummary summary() const;
  /// Ends the run: frame sinks finish, telemetry and summary.json are committed (with
  /// "interrupted": true when the run was stopped early). Returns the summary.
  RunSummary finish(bool interrupted = false);

 private:
  void apply(const Command& command);
  void log();
  void frames();

  const Scene* scene_;
  std::uint64_t seed_;
  SessionOptions options_;
  std::unique_ptr<World> world_;
  std::unique_ptr<TelemetryWriter> telemetry_;
  std::unique_ptr<SensorSystem> sensors_;
  std::vector<ctrl::MetricsAccumulator> metrics_;
  SeparationTracker separation_;
  PlotRecorder plots_;
  std::vector<Eigen::Vector3d> log_positions_;  ///< log()'s scratch, kept to spare an allocation per sample
  std::vector<bool> log_active_;
  std::vector<Command> pending_;
  std::vector<TickListener*> listeners_;
  std::vector<TickObserver*> observers_;
  struct Sink {
    FrameSink* sink;
    double fps;
    long next = 0;  ///< index of the next frame
  };
  std::vector<Sink> sinks_;
  std::vector<std::string> messages_;
  long log_every_ = 1;
  long ticks_ = 0;
  bool paused_ = false;
  bool single_step_ = false;
  double start_wall_ = 0.0;
};

}  // namespace dronesim
