#include "engine/env_core.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace dronesim {
namespace {

/// Uniform in [-h, h] from one draw (53 bits).
double uniform(SplitMix64& rng, double h) { return h * (2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0); }
double unit(SplitMix64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double clip(float v) { return std::min(1.0, std::max(-1.0, static_cast<double>(v))); }

}  // namespace

int EnvTask::action_size() const {
  switch (action) {
    case Action::thrust:
      return 1;
    case Action::target:
    case Action::velocity:
      return 3;
    default:
      return 4;
  }
}

int EnvTask::observation_size() const { return 13 + (observe_rotors ? 4 : 0) + action_history * action_size() + 6 * neighbours; }

std::string check_task(const EnvTask& t, const Scene& scene) {
  const auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (t.ticks_per_step < 1 || t.ticks_per_step > 100000) return "ticks_per_step: expected 1 to 100000";
  if (t.max_steps < 1 || t.max_steps > 100000000) return "max_steps: expected 1 to 1e8";
  if (bad(t.bounds, 1e-6, 1e6)) return "bounds: expected a positive number of metres";
  if (bad(t.floor, -1e6, 1e6)) return "floor: expected a finite height";
  if (bad(t.reach, 0.0, 1e6) || bad(t.max_speed, 0.0, 1e3)) return "reach, max_speed: expected finite numbers >= 0";
  for (const auto& [name, v, hi] : {std::tuple{"start_position", t.start_position, 1e3}, {"start_velocity", t.start_velocity, 100.0},
                                    {"start_attitude", t.start_attitude, M_PI}, {"start_rates", t.start_rates, 100.0},
                                    {"mass", t.mass, 0.9}, {"inertia", t.inertia, 0.9}, {"thrust_coefficient", t.thrust_coefficient, 0.9},
                                    {"torque_coefficient", t.torque_coefficient, 0.9}, {"motor_tau", t.motor_tau, 0.9}, {"drag", t.drag, 0.9},
                                    {"wind", t.wind, 100.0}, {"push_probability", t.push_probability, 1.0}, {"push_force", t.push_force, 1e3},
                                    {"push_duration", t.push_duration, 100.0}}) {
    if (bad(v, 0.0, hi)) return std::string(name) + ": expected a number from 0 to " + std::to_string(hi).substr(0, 6);
  }
  for (int k = 0; k < 3; ++k) {
    if (bad(t.goal_offset[k], -1e6, 1e6) || bad(t.goal_box[k], 0.0, 1e6)) return "goal: offset and box must be finite (box >= 0)";
  }
  if (t.action_history < 0 || t.action_history > 64) return "action_history: expected 0 to 64";
  if (t.neighbours < 0 || t.neighbours > 64) return "neighbours: expected 0 to 64";
  const EnvTask::Weights& w = t.reward;
  for (double v : {w.alive, w.dist, w.rates, w.action, w.progress, w.goal, w.crash, w.collision}) {
    if (bad(v, -1e6, 1e6)) return "reward: weights must be finite";
  }
  if (bad(w.dist_scale, 1e-9, 1e6) || bad(w.rates_scale, 1e-9, 1e6) || bad(w.goal_radius, 0.0, 1e6))
    return "reward: dist_scale and rates_scale must be positive, goal_radius >= 0";
  if (scene.drones.empty()) return "the scene has no drones";
  for (const DroneDesc& d : scene.drones) {
    const bool external = d.controller.type == ctrl::ControllerType::external;
    const bool wants_rotors = t.action == EnvTask::Action::rotors || t.action == EnvTask::Action::thrust;
    const bool wants_ctbr = t.action == EnvTask::Action::ctbr;
    if ((wants_rotors || wants_ctbr) &&
        !(external && d.controller.input == (wants_rotors ? ctrl::ExternalInput::rotors : ctrl::ExternalInput::ctbr)))
      return "drone '" + d.name + "': the action needs controller {type: external, input: " + (wants_rotors ? "rotors" : "ctbr") + "}";
    if (!wants_rotors && !wants_ctbr && (external || d.controller.type == ctrl::ControllerType::open_loop))
      return "drone '" + d.name + "': target and velocity actions need a position controller (cascaded or lqr)";
  }
  return "";
}

struct EnvBatch::Env {
  std::unique_ptr<World> world;
  std::unique_ptr<SensorSystem> sensors;
  SplitMix64 rng;
  std::vector<InitialState> starts;
  std::vector<Eigen::Vector3d> goals;
  std::vector<double> prev_distance, returns;
  std::vector<int> prev_collisions, prev_hits;
  std::vector<QuadrotorModel> plants;
  std::vector<float> history;  ///< N H k, newest first
  std::vector<char> active;
  std::vector<std::pair<double, std::size_t>> near;  ///< neighbours' scratch
  bool pending_reset = false;
  bool started = false;
  long steps = 0;
};

EnvBatch::EnvBatch(const Scene& scene, const EnvTask& task, std::size_t worlds, unsigned threads)
    : scene_(&scene), task_(task), drones_(scene.drones.size()), action_size_(task.action_size()), obs_size_(task.observation_size()) {
  if (const std::string why = check_task(task, scene); !why.empty()) throw std::invalid_argument(why);
  if (worlds < 1) throw std::invalid_argument("num_envs: expected at least 1");
  bool has_sensors = false;
  for (const DroneDesc& d : scene.drones) {
    for (const SensorDesc& s : d.sensors) has_sensors = has_sensors || s.type != SensorDesc::Type::camera;
  }
  for (const DroneDesc& d : scene.drones) hover_.push_back(d.model->hover_speed(scene.world.gravity));
  for (std::size_t m = 0; m < worlds; ++m) {
    auto e = std::make_unique<Env>();
    e->world = std::make_unique<World>(scene, m);
    if (has_sensors) e->sensors = std::make_unique<SensorSystem>(*e->world, stream_seed(0, m), "");
    e->rng.seed(stream_seed(0x5eed, m));
    e->starts.resize(drones_);
    e->goals.assign(drones_, Eigen::Vector3d::Zero());
    e->prev_distance.assign(drones_, 0.0);
    e->returns.assign(drones_, 0.0);
    e->prev_collisions.assign(drones_, 0);
    e->prev_hits.assign(drones_, 0);
    e->history.assign(drones_ * static_cast<std::size_t>(task.action_history * action_size_), 0.0f);
    e->active.assign(drones_, 1);
    for (const DroneDesc& d : scene.drones) e->plants.push_back(*d.model);
    for (std::size_t i = 0; i < drones_; ++i) e->world->set_plant(i, e->plants[i]);
    worlds_.push_back(std::move(e));
  }
  const std::size_t md = worlds * drones_;
  obs.assign(md * static_cast<std::size_t>(obs_size_), 0.0f);
  final_obs = obs;
  reward.assign(md, 0.0);
  terminated.assign(md, 0);
  truncated.assign(md, 0);
  active.assign(md, 1);
  distance.assign(md, 0.0);
  crashed.assign(md, 0);
  out_of_bounds.assign(md, 0);
  hit_obstacle.assign(md, 0);
  world_terminated.assign(worlds, 0);
  world_truncated.assign(worlds, 0);
  was_reset.assign(worlds, 0);
  time.assign(worlds, 0.0);
  steps.assign(worlds, 0);
  episode_return.assign(worlds, 0.0);
  if (threads > 1 && worlds > 1) pool_ = std::make_unique<ParallelFor>(std::min<unsigned>(threads, static_cast<unsigned>(worlds)));
}

EnvBatch::~EnvBatch() = default;

const World& EnvBatch::world(std::size_t m) const { return *worlds_[m]->world; }
World& EnvBatch::mutable_world(std::size_t m) { return *worlds_[m]->world; }
const SensorSystem* EnvBatch::sensors(std::size_t m) const { return worlds_[m]->sensors.get(); }
const Eigen::Vector3d& EnvBatch::goal(std::size_t m, std::size_t i) const { return worlds_[m]->goals[i]; }
const QuadrotorModel& EnvBatch::plant(std::size_t m, std::size_t i) const { return worlds_[m]->plants[i]; }

void EnvBatch::set_goal(std::size_t m, std::size_t i, const Eigen::Vector3d& goal) {
  Env& e = *worlds_[m];
  e.goals[i] = goal;
  e.prev_distance[i] = (e.world->drone(i).quad->position() - goal).norm();
  write_observation(m, obs.data() + m * drones_ * static_cast<std::size_t>(obs_size_));
}

void EnvBatch::reset(const std::vector<char>& mask, const std::vector<std::uint64_t>& seeds, const std::vector<char>& has_seed) {
  for (std::size_t m = 0; m < worlds_.size(); ++m) {
    if (!mask.empty() && !mask[m]) continue;
    if (m < has_seed.size() && has_seed[m]) worlds_[m]->rng.seed(seeds[m]);
    reset_world(m);
  }
}

void EnvBatch::reset_world(std::size_t m) {
  Env& e = *worlds_[m];
  const EnvTask& t = task_;
  const Scene& scene = *scene_;
  // The episode's draws, in a fixed order from the world's own stream.
  const std::uint64_t world_seed = e.rng();
  for (std::size_t i = 0; i < drones_; ++i) {
    const DroneDesc& d = scene.drones[i];
    InitialState s = d.init;
    for (int k = 0; k < 3; ++k) s.p_W[k] += uniform(e.rng, t.start_position);
    for (int k = 0; k < 3; ++k) s.v_W[k] += uniform(e.rng, t.start_velocity);
    const double roll = uniform(e.rng, t.start_attitude), pitch = uniform(e.rng, t.start_attitude), yaw = uniform(e.rng, t.start_attitude);
    s.q_WB = (s.q_WB * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                 .normalized();
    for (int k = 0; k < 3; ++k) s.w_B[k] += uniform(e.rng, t.start_rates);
    e.starts[i] = s;
    Eigen::Vector3d goal = d.init.p_W + t.goal_offset;
    for (int k = 0; k < 3; ++k) goal[k] += uniform(e.rng, t.goal_box[k]);
    e.goals[i] = goal;
    // The plant: the nominal model, scaled.
    const QuadrotorModel& nominal = *d.model;
    QuadrotorModel& p = e.plants[i];
    p.mass = nominal.mass * (1.0 + uniform(e.rng, t.mass));
    p.inertia = nominal.inertia * (1.0 + uniform(e.rng, t.inertia));
    p.c_f = nominal.c_f * (1.0 + uniform(e.rng, t.thrust_coefficient));
    p.c_d = nominal.c_d * (1.0 + uniform(e.rng, t.torque_coefficient));
    p.motor_tau = nominal.motor_tau * (1.0 + uniform(e.rng, t.motor_tau));
    const double drag = 1.0 + uniform(e.rng, t.drag);
    p.drag_linear = nominal.drag_linear * drag;
    p.drag_rotor = nominal.drag_rotor * drag;
    // Motors start at the nominal hover speed (what the controller would hold).
    e.starts[i].rotor_speed = d.init.rotor_speed >= 0.0 ? d.init.rotor_speed : hover_[i];
  }
  World& w = *e.world;
  w.restart(e.starts, world_seed);
  for (std::size_t i = 0; i < drones_; ++i) w.set_plant(i, e.plants[i]);
  if (t.wind > 0.0) {
    WindDesc wind = scene.world.wind;
    const double speed = t.wind * unit(e.rng), heading = 2.0 * M_PI * unit(e.rng);
    wind.velocity = scene.world.wind.velocity + Eigen::Vector3d(speed * std::cos(heading), speed * std::sin(heading), 0.0);
    w.set_wind(wind);
  }
  for (std::size_t i = 0; i < drones_; ++i) {
    e.prev_distance[i] = (w.drone(i).quad->position() - e.goals[i]).norm();
    e.prev_collisions[i] = 0;
    e.prev_hits[i] = 0;
    e.returns[i] = 0.0;
    e.active[i] = 1;
  }
  if (e.sensors) {
    e.sensors->restart(w, stream_seed(world_seed, 1u << 20));  // new noise each episode, from its seed
    e.sensors->sample(w, true);                                 // the first observation sees them
  }
  std::fill(e.history.begin(), e.history.end(), 0.0f);
  e.pending_reset = false;
  e.started = true;
  e.steps = 0;
  const std::size_t row = m * drones_;
  for (std::size_t i = 0; i < drones_; ++i) {
    active[row + i] = 1;
    distance[row + i] = e.prev_distance[i];
  }
  time[m] = 0.0;
  steps[m] = 0;
  episode_return[m] = 0.0;
  write_observation(m, obs.data() + row * static_cast<std::size_t>(obs_size_));
}

void EnvBatch::step(const float* actions) {
  for (const auto& e : worlds_) {
    if (!e->started) throw std::logic_error("step: call reset() first");
  }
  const std::size_t per_world = drones_ * static_cast<std::size_t>(action_size_);
  const auto chunk = [&](std::size_t begin, std::size_t end) {
    for (std::size_t m = begin; m < end; ++m) step_world(m, actions + m * per_world);
  };
  if (pool_) pool_->run(worlds_.size(), chunk);
  else chunk(0, worlds_.size());
}

void EnvBatch::step_world(std::size_t m, const float* actions) {
  Env& e = *worlds_[m];
  const std::size_t row = m * drones_;
  std::fill_n(terminated.begin() + static_cast<std::ptrdiff_t>(row), drones_, 0);
  std::fill_n(truncated.begin() + static_cast<std::ptrdiff_t>(row), drones_, 0);
  std::fill_n(crashed.begin() + static_cast<std::ptrdiff_t>(row), drones_, 0);
  std::fill_n(out_of_bounds.begin() + static_cast<std::ptrdiff_t>(row), drones_, 0);
  std::fill_n(hit_obstacle.begin() + static_cast<std::ptrdiff_t>(row), drones_, 0);
  std::fill_n(reward.begin() + static_cast<std::ptrdiff_t>(row), drones_, 0.0);
  world_terminated[m] = world_truncated[m] = was_reset[m] = 0;
  if (e.pending_reset) {
    // Next-step autoreset (Gymnasium 1.x's default): this step's action is not used.
    reset_world(m);
    was_reset[m] = 1;
    return;
  }
  apply_actions(m, actions);
  World& w = *e.world;
  for (long k = 0; k < task_.ticks_per_step; ++k) {
    w.step();
    if (e.sensors) e.sensors->sample(w);
  }
  ++e.steps;
  evaluate(m, actions);
  float* o = obs.data() + row * static_cast<std::size_t>(obs_size_);
  write_observation(m, o);
  if (world_terminated[m] || world_truncated[m]) {
    switch (task_.autoreset) {
      case EnvTask::Autoreset::next_step:
        e.pending_reset = true;
        break;
      case EnvTask::Autoreset::same_step:
        std::copy_n(o, drones_ * static_cast<std::size_t>(obs_size_), final_obs.begin() + static_cast<std::ptrdiff_t>(row * obs_size_));
        {
          // The ended episode's outputs stay; only the observation (and counters) are the new one's.
          const double ret = episode_return[m];
          const long n = e.steps;
          const double t = time[m];
          reset_world(m);
          episode_return[m] = ret;
          steps[m] = n;
          time[m] = t;
        }
        break;
      case EnvTask::Autoreset::disabled:
        break;
    }
  }
}

void EnvBatch::apply_actions(std::size_t m, const float* a) {
  Env& e = *worlds_[m];
  World& w = *e.world;
  const double g = scene_->world.gravity;
  const auto k = static_cast<std::size_t>(action_size_);
  for (std::size_t i = 0; i < drones_; ++i) {
    const float* ai = a + i * k;
    if (!e.active[i]) continue;
    const DroneDesc& d = scene_->drones[i];
    const QuadrotorModel& nominal = *d.model;
    switch (task_.action) {
      case EnvTask::Action::rotors: {
        const double wh = hover_[i];
        w.set_external_command(i, Eigen::Vector4d(wh * (1.0 + 0.05 * clip(ai[0])), wh * (1.0 + 0.05 * clip(ai[1])),
                                                  wh * (1.0 + 0.05 * clip(ai[2])), wh * (1.0 + 0.05 * clip(ai[3]))));
        break;
      }
      case EnvTask::Action::thrust:
        w.set_external_command(i, Eigen::Vector4d::Constant(hover_[i] * (1.0 + 0.05 * clip(ai[0]))));
        break;
      case EnvTask::Action::ctbr:
        w.set_external_command(
            i, Eigen::Vector4d(nominal.mass * g * (1.0 + 0.5 * clip(ai[0])), M_PI * clip(ai[1]), M_PI * clip(ai[2]), M_PI * clip(ai[3])));
        break;
      case EnvTask::Action::target:
        w.set_target(i, e.goals[i] + task_.reach * Eigen::Vector3d(clip(ai[0]), clip(ai[1]), clip(ai[2])));
        break;
      case EnvTask::Action::velocity: {
        ctrl::Setpoint sp;
        sp.p_W = w.drone(i).quad->position();
        sp.v_W = task_.max_speed * Eigen::Vector3d(clip(ai[0]), clip(ai[1]), clip(ai[2]));
        sp.yaw = d.yaw;
        w.set_setpoint(i, sp);
        break;
      }
    }
    if (task_.action_history > 0) {
      float* h = e.history.data() + i * static_cast<std::size_t>(task_.action_history) * k;
      std::copy_backward(h, h + (task_.action_history - 1) * k, h + task_.action_history * k);
      for (std::size_t j = 0; j < k; ++j) h[j] = static_cast<float>(clip(ai[j]));
    }
    if (task_.push_probability > 0.0 && unit(e.rng) < task_.push_probability) {
      const double heading = 2.0 * M_PI * unit(e.rng);
      w.push(i, task_.push_force * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0), task_.push_duration);
    }
  }
}

void EnvBatch::evaluate(std::size_t m, const float* a) {
  Env& e = *worlds_[m];
  const World& w = *e.world;
  const EnvTask::Weights& r = task_.reward;
  const std::size_t row = m * drones_;
  const auto k = static_cast<std::size_t>(action_size_);
  bool any_terminated = false, any_active = false;
  double sum = 0.0;
  for (std::size_t i = 0; i < drones_; ++i) {
    if (!e.active[i]) continue;
    const DroneRuntime& dr = w.drone(i);
    const ctrl::State x = dr.quad->state();
    const double d = (x.p_W - e.goals[i]).norm();
    const bool out = (x.p_W - e.starts[i].p_W).cwiseAbs().maxCoeff() > task_.bounds || x.p_W.z() < task_.floor || !dr.in_world;
    const bool hit = dr.obstacle_collisions > e.prev_hits[i];
    const int bumps = dr.collisions - e.prev_collisions[i];
    e.prev_hits[i] = dr.obstacle_collisions;
    e.prev_collisions[i] = dr.collisions;
    double ri;
    if (dr.crashed || out || hit) {
      ri = -r.crash;
      terminated[row + i] = 1;
      crashed[row + i] = dr.crashed;
      out_of_bounds[row + i] = out;
      hit_obstacle[row + i] = hit;
      e.active[i] = 0;
      any_terminated = true;
    } else {
      double a2 = 0.0;
      for (std::size_t j = 0; j < k; ++j) a2 += clip(a[i * k + j]) * clip(a[i * k + j]);
      ri = r.alive - r.dist * std::min(1.0, d / r.dist_scale) - r.rates * std::min(1.0, x.w_B.norm() / r.rates_scale) -
           r.action * std::min(1.0, a2 / static_cast<double>(k)) + r.progress * (e.prev_distance[i] - d) +
           (d < r.goal_radius ? r.goal : 0.0) - r.collision * bumps;
      any_active = true;
    }
    reward[row + i] = ri;
    e.returns[i] += ri;
    e.prev_distance[i] = d;
    distance[row + i] = d;
  }
  for (std::size_t i = 0; i < drones_; ++i) {
    sum += e.returns[i];
    active[row + i] = e.active[i];
  }
  episode_return[m] = sum / static_cast<double>(drones_);
  time[m] = w.time();
  steps[m] = e.steps;
  const bool ended = task_.any_done ? any_terminated : !any_active;
  if (ended) {
    world_terminated[m] = 1;
  } else if (e.steps >= task_.max_steps) {
    world_truncated[m] = 1;
    for (std::size_t i = 0; i < drones_; ++i) truncated[row + i] = e.active[i];
  }
}

void EnvBatch::write_observation(std::size_t m, float* out) {
  Env& e = *worlds_[m];
  const World& w = *e.world;
  const auto k = static_cast<std::size_t>(action_size_);
  const auto D = static_cast<std::size_t>(obs_size_);
  std::vector<std::pair<double, std::size_t>>& near = e.near;
  for (std::size_t i = 0; i < drones_; ++i) {
    float* o = out + i * D;
    const ctrl::State x = w.drone(i).quad->state();
    const Eigen::Vector3d err = x.p_W - e.goals[i];
    for (int j = 0; j < 3; ++j) {
      o[j] = static_cast<float>(err[j]);
      o[3 + j] = static_cast<float>(x.v_W[j]);
      o[10 + j] = static_cast<float>(x.w_B[j]);
    }
    o[6] = static_cast<float>(x.q_WB.w());
    o[7] = static_cast<float>(x.q_WB.x());
    o[8] = static_cast<float>(x.q_WB.y());
    o[9] = static_cast<float>(x.q_WB.z());
    std::size_t at = 13;
    if (task_.observe_rotors) {
      const Eigen::Vector4d& s = w.drone(i).quad->rotor_speeds();
      for (int j = 0; j < 4; ++j) o[at + j] = static_cast<float>((s[j] / hover_[i] - 1.0) / 0.05);
      at += 4;
    }
    if (task_.action_history > 0) {
      const std::size_t n = static_cast<std::size_t>(task_.action_history) * k;
      std::copy_n(e.history.data() + i * n, n, o + at);
      at += n;
    }
    if (task_.neighbours > 0) {
      near.clear();
      for (std::size_t j = 0; j < drones_; ++j) {
        if (j == i || !e.active[j]) continue;
        near.emplace_back((w.drone(j).quad->position() - x.p_W).squaredNorm(), j);
      }
      const std::size_t K = std::min(near.size(), static_cast<std::size_t>(task_.neighbours));
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(K), near.end());
      std::fill(o + at, o + at + 6 * static_cast<std::size_t>(task_.neighbours), 0.0f);
      for (std::size_t n = 0; n < K; ++n) {
        const ctrl::State y = w.drone(near[n].second).quad->state();
        for (int j = 0; j < 3; ++j) {
          o[at + 6 * n + j] = static_cast<float>(y.p_W[j] - x.p_W[j]);
          o[at + 6 * n + 3 + j] = static_cast<float>(y.v_W[j] - x.v_W[j]);
        }
      }
    }
  }
}

}  // namespace dronesim
