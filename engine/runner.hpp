// Headless run of a scene: step the world, log telemetry, summarise each drone.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "controllers/metrics.hpp"
#include "engine/scene.hpp"

namespace dronesim {

class World;

/// Receives the world at each frame time (rendering lives outside the engine library).
class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void frame(const World& world, long index) = 0;
  virtual void finish() = 0;  ///< after the last frame of a complete run
};

struct RunOptions {
  std::optional<double> duration;       ///< overrides the scene's, s
  std::optional<std::uint64_t> seed;    ///< overrides the scene's
  std::string out_dir;                  ///< where telemetry.csv and summary.json go ("" = none)
  bool progress = false;                ///< progress bar on stderr
  FrameSink* frames = nullptr;          ///< rendered frames, if any
  double fps = 30.0;                    ///< frame rate for `frames`, Hz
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
  double state_cost = 0.0;    ///< LQR only: integral of x^T Q x
  double control_cost = 0.0;  ///< LQR only: integral of u^T R u
};

struct RunSummary {
  std::string scene;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  double physics_hz = 0.0;
  std::uint64_t seed = 0;
  std::vector<DroneSummary> drones;
};

/// Runs the scene; with options.out_dir set writes DIR/telemetry.csv and DIR/summary.json,
/// each complete or not at all. Throws std::runtime_error on I/O failure.
RunSummary run_scene(const Scene& scene, const RunOptions& options);

nlohmann::json to_json(const RunSummary& summary);

}  // namespace dronesim
