#include "engine/session.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <cmath>
#include <filesystem>

#include "engine/telemetry.hpp"

namespace dronesim {
namespace {

double wall_now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

DroneSummary summarise(const DroneRuntime& d, const ctrl::MetricsAccumulator& m) {
  DroneSummary s;
  s.name = d.desc->name;
  s.model = d.desc->model->name;
  s.controller = ctrl::to_string(d.controller->config().type);
  s.final_position = m.samples() == 0 ? d.quad->position() : m.last_position();
  s.tracking = m.tracking();
  s.step_time_s = d.target_changed_at;
  s.step = m.step();
  s.crashed = d.crashed;
  s.crash_reason = d.crash_reason;
  s.crash_time_s = d.crash_time;
  s.collisions = d.collisions;
  s.obstacle_collisions = d.obstacle_collisions;
  s.first_obstacle = d.first_obstacle;
  s.first_obstacle_time_s = d.first_obstacle_time;
  s.state_cost = d.controller->diagnostics().state_cost;
  s.control_cost = d.controller->diagnostics().control_cost;
  return s;
}

}  // namespace

namespace {
/// The files a run puts in its --out folder (the sensors' and cameras' folders are replaced whole).
const std::vector<std::string> kOutputFiles = {"telemetry.csv", "summary.json", "ranges.csv", "imu.csv", "plots.png"};
}  // namespace

Session::Session(const Scene& scene, const SessionOptions& options)
    : scene_(&scene),
      seed_(options.seed.value_or(scene.seed)),
      options_(options),
      world_(std::make_unique<World>(scene, seed_)),
      metrics_(world_->size()),
      log_every_(std::lround(scene.world.physics_hz / scene.world.log_hz)),
      start_wall_(wall_now()) {
  if (!options.out_dir.empty()) {
    prepare_out_dir(options.out_dir, kOutputFiles);
    telemetry_ = std::make_unique<TelemetryWriter>(options.out_dir + "/telemetry.csv");
  }
  sensors_ = std::make_unique<SensorSystem>(*world_, seed_, options.out_dir);
  if (sensors_->empty()) sensors_.reset();
  else sensors_->sample(*world_);
  log();
}

Session::~Session() = default;

void Session::submit(Command command) { pending_.push_back(std::move(command)); }

void Session::add_frame_sink(FrameSink* sink, double fps) {
  sinks_.push_back({sink, fps, 0});
  frames();  // frame 0 shows the start
}

void Session::add_observer(TickObserver* observer) {
  observers_.push_back(observer);
  observer->after_tick(*this);
}

bool Session::input_pending() const {
  for (const TickListener* l : listeners_) {
    if (l->has_pending_input()) return true;
  }
  return false;
}

void Session::apply(const Command& command) {
  World& w = *world_;
  std::visit(
      [&](const auto& c) {
        using T = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<T, cmd::SetTarget>) {
          w.set_target(c.drone, c.p_W, c.yaw);
        } else if constexpr (std::is_same_v<T, cmd::AppendWaypoint>) {
          w.append_waypoint(c.drone, c.p_W);
        } else if constexpr (std::is_same_v<T, cmd::SetController>) {
          const std::string why = w.set_controller(c.drone, c.config);
          if (!why.empty()) messages_.push_back(w.drone(c.drone).desc->name + ": controller kept: " + why);
        } else if constexpr (std::is_same_v<T, cmd::SetWind>) {
          w.set_wind(c.wind);
        } else if constexpr (std::is_same_v<T, cmd::Push>) {
          w.push(c.drone, c.force_W, c.duration);
        } else if constexpr (std::is_same_v<T, cmd::SetExternal>) {
          const std::string why = w.set_external_command(c.drone, c.u);
          if (!why.empty()) messages_.push_back(w.drone(c.drone).desc->name + ": command refused: " + why);
        } else if constexpr (std::is_same_v<T, cmd::SetTrajectory>) {
          w.set_trajectory(c.drone, *c.trajectory);
        } else if constexpr (std::is_same_v<T, cmd::Pause>) {
          paused_ = c.paused;
        } else if constexpr (std::is_same_v<T, cmd::SingleStep>) {
          single_step_ = true;
        } else if constexpr (std::is_same_v<T, cmd::Reset>) {
          w.reset();
          for (ctrl::MetricsAccumulator& m : metrics_) m = ctrl::MetricsAccumulator{};
          separation_ = SeparationTracker{};
          plots_.clear();
          if (sensors_) {
            sensors_->restart(w);
            sensors_->sample(w);
          }
          for (TickObserver* o : observers_) {
            o->restart(*this);
            o->after_tick(*this);
          }
          if (telemetry_) {
            telemetry_->restart();
            // Said, not silent: the files held the run so far, and it is gone.
            messages_.push_back("reset: " + options_.out_dir + "/telemetry.csv starts again (the run so far is discarded)");
          }
          log();
        }
      },
      command);
}

bool Session::step() {
  for (TickListener* l : listeners_) l->before_tick(*this);
  // Commands queued while applying (none today) wait for the next boundary.
  std::vector<Command> now;
  now.swap(pending_);
  for (const Command& c : now) apply(c);
  if (paused_ && !single_step_) return false;
  single_step_ = false;
  world_->step();
  ++ticks_;
  if (sensors_) sensors_->sample(*world_);
  for (TickObserver* o : observers_) o->after_tick(*this);
  if (world_->tick() % log_every_ == 0) log();
  frames();
  return true;
}

long Session::step_until(double t) {
  long taken = 0;
  while (world_->time() < t - 0.5 * world_->dt()) {
    if (!step()) break;
    ++taken;
  }
  return taken;
}

void Session::log() {
  const World& w = *world_;
  if (telemetry_) telemetry_->write(w);
  const double t = w.time();
  log_positions_.resize(w.size());
  log_active_.resize(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const DroneRuntime& d = w.drone(i);
    log_positions_[i] = d.quad->position();
    log_active_[i] = !d.crashed;
    metrics_[i].add(t, log_positions_[i], d.setpoint.p_W, d.position_at_change);
  }
  separation_.add(t, log_positions_, log_active_);
  plots_.add(w, separation_.last());
}

std::string Session::write_plots(const std::string& path) const {
  namespace fs = std::filesystem;
  const fs::path target = fs::absolute(path);
  const std::string dir = target.parent_path().string();
  const std::string png = target.filename().string() + ".tmp";
  std::string script;  // DIR/.NAME.gp.tmp, removed once drawn
  try {
    script = write_temporary(dir + "/." + target.filename().string() + ".gp",
                             plots_.script(*world_, scene_->name + ": " + std::to_string(world_->size()) + " drone" +
                                                        (world_->size() == 1 ? "" : "s") + ", seed " + std::to_string(seed_),
                                                    png));
  } catch (const std::exception& e) {
    return e.what();
  }
  std::string why = run_gnuplot(dir, fs::path(script).filename().string(), "");
  std::remove(script.c_str());
  if (why.empty() && std::rename((dir + "/" + png).c_str(), target.c_str()) != 0) why = std::string("cannot write ") + path + ": " + std::strerror(errno);
  if (!why.empty()) std::remove((dir + "/" + png).c_str());
  return why;
}

void Session::frames() {
  const double hz = scene_->world.physics_hz;
  for (Sink& s : sinks_) {
    if (ticks_ == std::llround(static_cast<double>(s.next) * hz / s.fps)) s.sink->frame(*this, s.next++);
  }
}

double Session::wall_seconds() const { return wall_now() - start_wall_; }

RunSummary Session::summary() const {
  const World& w = *world_;
  RunSummary summary;
  summary.scene = scene_->name;
  summary.sim_time_s = w.time();
  summary.wall_time_s = wall_seconds();
  summary.real_time_factor = summary.wall_time_s > 0.0 ? w.time() / summary.wall_time_s : 0.0;
  summary.physics_hz = scene_->world.physics_hz;
  summary.seed = seed_;
  for (std::size_t i = 0; i < w.size(); ++i) summary.drones.push_back(summarise(w.drone(i), metrics_[i]));
  SwarmSummary& sw = summary.swarm;
  sw.separation_found = separation_.found();
  if (sw.separation_found) {
    sw.min_separation_m = separation_.min_separation();
    sw.closest_a = summary.drones[separation_.a()].name;
    sw.closest_b = summary.drones[separation_.b()].name;
    sw.closest_at_s = separation_.time();
  }
  int contacts = 0;
  sw.worst_final_error_m = -1.0;
  for (const DroneSummary& d : summary.drones) {
    contacts += d.collisions;
    if (d.crashed) sw.crashed.push_back(d.name);
    else if (d.tracking.final_error > sw.worst_final_error_m) {
      sw.worst_final_error_m = d.tracking.final_error;
      sw.worst_drone = d.name;
    }
  }
  sw.collisions = (contacts + 1) / 2;  // each contact counts for both drones
  return summary;
}

RunSummary Session::finish(bool interrupted) {
  RunSummary s = summary();
  s.interrupted = interrupted;
  for (Sink& sink : sinks_) sink.sink->finish();
  if (telemetry_) {
    // Both or neither: the summary is written whole before the telemetry is committed.
    const std::string summary_path = options_.out_dir + "/summary.json";
    check_nothing_in_the_way(options_.out_dir, kOutputFiles);  // (a folder made there during the run)
    const std::string summary_tmp = write_temporary(summary_path, to_json(s).dump(2) + "\n");
    try {
      telemetry_->commit();
      if (sensors_) sensors_->commit();
      for (TickObserver* o : observers_) o->commit();
    } catch (...) {
      std::remove(summary_tmp.c_str());
      throw;
    }
    telemetry_.reset();
    const std::string plots_path = options_.out_dir + "/plots.png";
    if (options_.plots) {
      const std::string why = write_plots(plots_path);
      if (!why.empty()) {
        messages_.push_back("plots.png not drawn: " + why);
        std::remove(plots_path.c_str());  // not an earlier run's in its place
      }
    } else {
      std::remove(plots_path.c_str());  // an earlier run's: the folder describes this one
    }
    if (std::rename(summary_tmp.c_str(), summary_path.c_str()) != 0) {
      // Neither, then: the telemetry just put in place goes too.
      const std::string why = std::strerror(errno);
      std::remove(summary_tmp.c_str());
      std::remove((options_.out_dir + "/telemetry.csv").c_str());
      std::remove(plots_path.c_str());
      throw std::runtime_error("cannot write " + summary_path + ": " + why);
    }
  }
  return s;
}

nlohmann::json to_json(const RunSummary& s) {
  nlohmann::json j;
  j["scene"] = s.scene;
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.real_time_factor;
  j["physics_hz"] = s.physics_hz;
  j["seed"] = s.seed;
  if (s.interrupted) j["interrupted"] = true;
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
    o["obstacle_collisions"] = d.obstacle_collisions;
    o["first_obstacle_hit"] = d.first_obstacle.empty() ? nlohmann::json(nullptr)
                                                       : nlohmann::json({{"obstacle", d.first_obstacle}, {"t", d.first_obstacle_time_s}});
    if (d.controller == "lqr") {
      o["lqr_cost"] = {{"state", d.state_cost}, {"control", d.control_cost}, {"total", d.state_cost + d.control_cost}};
    }
    j["drones"].push_back(std::move(o));
  }
  const SwarmSummary& sw = s.swarm;
  nlohmann::json w;
  w["drones"] = s.drones.size();
  w["min_separation_m"] = sw.separation_found ? nlohmann::json(sw.min_separation_m) : nlohmann::json(nullptr);
  w["closest_pair"] = sw.separation_found ? nlohmann::json::array({sw.closest_a, sw.closest_b}) : nlohmann::json(nullptr);
  w["closest_at_s"] = sw.separation_found ? nlohmann::json(sw.closest_at_s) : nlohmann::json(nullptr);
  if (!sw.separation_found && s.drones.size() > 1) {
    w["note"] = "no two drones came within " + ctrl::format_number(SeparationTracker::kNearby) + " m";
  }
  w["collisions"] = sw.collisions;
  w["worst_final_error_m"] = sw.worst_drone.empty() ? nlohmann::json(nullptr) : nlohmann::json(sw.worst_final_error_m);
  w["worst_final_error_drone"] = sw.worst_drone.empty() ? nlohmann::json(nullptr) : nlohmann::json(sw.worst_drone);
  w["crashed"] = sw.crashed;
  j["swarm"] = std::move(w);
  return j;
}

}  // namespace dronesim
