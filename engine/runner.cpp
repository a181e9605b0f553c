#include "engine/runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "engine/telemetry.hpp"
#include "engine/world.hpp"

namespace dronesim {
namespace {

/// Samples kept for the end-of-run metrics, at the log rate.
struct Trace {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Vector3d> ref;
};

void record(const World& world, std::vector<Trace>& traces) {
  for (std::size_t i = 0; i < world.size(); ++i) {
    traces[i].t.push_back(world.time());
    traces[i].p.push_back(world.drone(i).quad->state().p_W);
    traces[i].ref.push_back(world.drone(i).setpoint.p_W);
  }
}

DroneSummary summarise(const DroneRuntime& d, const Trace& tr) {
  DroneSummary s;
  s.name = d.desc->name;
  s.model = d.desc->model->name;
  s.controller = ctrl::to_string(d.desc->controller.type);
  s.final_position = tr.p.back();
  s.tracking = ctrl::tracking_metrics(tr.p, tr.ref);
  s.step_time_s = d.target_changed_at;
  // The step runs from the last change of reference to the end of the run.
  std::size_t from = 0;
  while (from < tr.t.size() && tr.t[from] < d.target_changed_at - 1e-9) ++from;
  const std::vector<double> t(tr.t.begin() + static_cast<long>(from), tr.t.end());
  const std::vector<Eigen::Vector3d> p(tr.p.begin() + static_cast<long>(from), tr.p.end());
  s.step = ctrl::step_metrics_3d(t, p, d.position_at_change, d.setpoint.p_W);
  s.crashed = d.crashed;
  s.crash_reason = d.crash_reason;
  s.crash_time_s = d.crash_time;
  s.collisions = d.collisions;
  s.state_cost = d.controller->diagnostics().state_cost;
  s.control_cost = d.controller->diagnostics().control_cost;
  return s;
}

void draw_progress(double frac, double rtf) {
  const int width = 40;
  const int filled = static_cast<int>(frac * width);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1fx real time", filled, "########################################",
               width - filled, "", static_cast<int>(frac * 100.0), rtf);
  std::fflush(stderr);
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  const double duration = options.duration.value_or(scene.duration);
  const std::uint64_t seed = options.seed.value_or(scene.seed);
  World world(scene, seed);
  const long total_ticks = std::lround(duration * scene.world.physics_hz);
  const long log_every = std::lround(scene.world.physics_hz / scene.world.log_hz);

  std::unique_ptr<TelemetryWriter> telemetry;
  if (!options.out_dir.empty()) {
    std::filesystem::create_directories(options.out_dir);
    telemetry = std::make_unique<TelemetryWriter>(options.out_dir + "/telemetry.csv");
  }
  std::vector<Trace> traces(world.size());
  const auto log = [&] {
    if (telemetry) telemetry->write(world);
    record(world, traces);
  };

  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const long progress_every = std::max(1L, total_ticks / 200);
  // Frame k is drawn at the tick nearest k / fps; drawing only reads the world.
  long frame_index = 0;
  const auto frame_tick = [&](long k) { return std::llround(static_cast<double>(k) * scene.world.physics_hz / options.fps); };
  const auto maybe_frame = [&] {
    if (options.frames && world.tick() == frame_tick(frame_index)) options.frames->frame(world, frame_index++);
  };
  log();
  maybe_frame();
  for (long k = 0; k < total_ticks; ++k) {
    world.step();
    if (world.tick() % log_every == 0) log();
    maybe_frame();
    if (options.progress && (k + 1) % progress_every == 0) {
      draw_progress(static_cast<double>(k + 1) / static_cast<double>(total_ticks), world.time() / std::max(1e-9, elapsed()));
    }
  }
  const double wall = elapsed();
  if (options.progress) std::fputc('\n', stderr);

  RunSummary summary;
  summary.scene = scene.name;
  summary.sim_time_s = world.time();
  summary.wall_time_s = wall;
  summary.real_time_factor = wall > 0.0 ? world.time() / wall : 0.0;
  summary.physics_hz = scene.world.physics_hz;
  summary.seed = seed;
  for (std::size_t i = 0; i < world.size(); ++i) summary.drones.push_back(summarise(world.drone(i), traces[i]));

  if (options.frames) options.frames->finish();
  if (telemetry) {
    telemetry->commit();
    write_file_atomically(options.out_dir + "/summary.json", to_json(summary).dump(2) + "\n");
  }
  return summary;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json j;
  j["scene"] = s.scene;
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.real_time_factor;
  j["physics_hz"] = s.physics_hz;
  j["seed"] = s.seed;
  j["drones"] = nlohmann::json::array();
  for (const DroneSummary& d : s.drones) {
    nlohmann::json o;
    o["name"] = d.name;
    o["model"] = d.model;
    o["controller"] = d.controller;
    o["final_position"] = {d.final_position.x(), d.final_position.y(), d.final_position.z()};
    o["final_error_m"] = number_or_null(d.tracking.final_error);
    o["rms_error_m"] = number_or_null(d.tracking.rms_error);
    o["max_error_m"] = number_or_null(d.tracking.max_error);
    o["overshoot_pct"] = number_or_null(d.step.overshoot_pct);
    o["rise_time_s"] = number_or_null(d.step.rise_time_s);
    o["settling_time_s"] = number_or_null(d.step.settling_time_s);
    o["steady_state_error_m"] = number_or_null(d.step.steady_state_error);
    o["step_time_s"] = d.step_time_s;
    o["crashed"] = d.crashed;
    o["crash_reason"] = d.crashed ? nlohmann::json(d.crash_reason) : nlohmann::json(nullptr);
    o["crash_time_s"] = d.crashed ? nlohmann::json(d.crash_time_s) : nlohmann::json(nullptr);
    o["collisions"] = d.collisions;
    if (d.controller == "lqr") {
      o["lqr_cost"] = {{"state", d.state_cost}, {"control", d.control_cost}, {"total", d.state_cost + d.control_cost}};
    }
    j["drones"].push_back(std::move(o));
  }
  return j;
}

}  // namespace dronesim
