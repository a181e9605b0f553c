// The learning environments' core: M independent worlds of the same scene (each with its N
// drones), stepped together in one call. Actions come in as one (M, N, k) array; observations,
// rewards, terminations and truncations go out as arrays; ended episodes reset inside, in place
// (World::restart: no rebuild, no parsing). Worlds are spread over a thread pool in contiguous
// chunks of world indices; each world touches only its own data and draws from its own random
// stream, so the results are bit-identical whatever the thread count.
//
// One env step: the action is mapped (below) to each drone's command, then ticks_per_step
// physics ticks, then per drone the observation and reward.
//
// Actions a (each component clipped to [-1, 1]; nominal model, the one the controller knows):
//   rotors   (k = 4) w_i = w_hover (1 + 0.05 a_i)             (gym-pybullet-drones' RPM)
//   thrust   (k = 1) w_1..4 = w_hover (1 + 0.05 a)            (its ONE_D_RPM)
//   ctbr     (k = 4) T = m g (1 + 0.5 a_0), w_d = pi a_1..3   (body-rate loop of the external controller)
//   target   (k = 3) p_d = goal + reach a                     (the model's cascaded controller)
//   velocity (k = 3) p_d = p, v_d = max_speed a              (its VEL, through the cascaded controller)
//
// Observation of drone i (float32, D numbers):
//   p - goal (3), v (3), q_WB w x y z (4), w_B (3);
//   with observe_rotors: (w_j / w_hover - 1) / 0.05 (4), the rotor speeds on the rotors action's scale;
//   with action_history H: the last H actions, newest first (H k; zeros after a reset);
//   with neighbours K: the K nearest other drones of its world still flying, nearest first,
//   p_j - p_i (3) and v_j - v_i (3) each (zeros where there are fewer).
//
// Reward of drone i at a step it survives (d: distance to its goal, m; w: |w_B|, rad/s):
//   r = alive - w_dist min(1, d / dist_scale) - w_rates min(1, w / rates_scale)
//       - w_action min(1, mean(a^2)) + w_progress (d_prev - d) + w_goal [d < goal_radius]
//       - w_collision (new drone-drone contacts)
// and -crash at the step it terminates (crashed, out of bounds, hit an obstacle); nothing after.
// With alive >= w_dist + w_rates + w_action the non-progress part of r is never negative, so a
// step survived is never worth less than the episode ended: surviving always beats ending early.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/parallel.hpp"
#include "engine/random.hpp"
#include "engine/scene.hpp"
#include "engine/sensors.hpp"
#include "engine/world.hpp"

namespace dronesim {

struct EnvTask {
  enum class Action { rotors, thrust, ctbr, target, velocity };
  enum class Autoreset { next_step, same_step, disabled };
  Action action = Action::rotors;
  Autoreset autoreset = Autoreset::next_step;
  long ticks_per_step = 10;  ///< physics ticks per env step
  long max_steps = 250;      ///< env steps, then truncated
  double bounds = 2.0;       ///< m from its start on any axis before a drone is out
  double floor = 0.05;       ///< m: lower than this is out
  double reach = 2.0;        ///< target action, m
  double max_speed = 1.0;    ///< velocity action, m/s
  bool any_done = true;      ///< a world's episode ends when any drone terminates (false: when all have)

  // Start states: uniform within +- these of the scene's start, per drone and reset.
  double start_position = 0.1;  ///< m, each axis
  double start_velocity = 0.2;  ///< m/s, each axis
  double start_attitude = 0.2;  ///< rad, roll, pitch and yaw each
  double start_rates = 0.5;     ///< rad/s, each body axis
  // Goals: the start + goal_offset + uniform within +- goal_box.
  Eigen::Vector3d goal_offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_box = Eigen::Vector3d::Zero();

  // Domain randomisation, per drone and reset: x (1 + u), u uniform in +- these (0: off).
  double mass = 0.0, inertia = 0.0, thrust_coefficient = 0.0, torque_coefficient = 0.0, motor_tau = 0.0, drag = 0.0;
  double wind = 0.0;  ///< steady horizontal wind per world and reset, speed uniform in [0, wind] m/s, any direction
  // Pushes: each step, each drone with this probability, a horizontal force of push_force N for push_duration s.
  double push_probability = 0.0, push_force = 0.0, push_duration = 0.1;

  bool observe_rotors = false;
  int action_history = 0;
  int neighbours = 0;

  struct Weights {
    double alive = 1.0, dist = 0.8, dist_scale = 1.0, rates = 0.1, rates_scale = 2.0 * M_PI, action = 0.1;
    double progress = 0.0, goal = 0.0, goal_radius = 0.1, crash = 10.0, collision = 1.0;
  } reward;

  int action_size() const;
  int observation_size() const;
};

/// Why an EnvTask cannot be used ("" fine): the field and what is wrong.
std::string check_task(const EnvTask& task, const Scene& scene);

class EnvBatch {
 public:
  /// M worlds of `scene` (which must outlive this). Its drones must take the action's commands
  /// (external rotors / ctbr, or a position controller for target and velocity). `threads` in
  /// all, the caller included.
  EnvBatch(const Scene& scene, const EnvTask& task, std::size_t worlds, unsigned threads);
  ~EnvBatch();

  std::size_t worlds() const { return worlds_.size(); }
  std::size_t drones() const { return drones_; }
  const EnvTask& task() const { return task_; }
  /// A task of the same action and observation sizes (check_task'ed by the caller) from now on.
  void set_task(const EnvTask& task) { task_ = task; }
  unsigned threads() const { return pool_ ? pool_->threads() : 1; }

  /// Resets the worlds whose mask entry is set (all: empty mask), each from seeds[m] when
  /// has_seed[m] (else its own stream goes on). Writes their observations.
  void reset(const std::vector<char>& mask, const std::vector<std::uint64_t>& seeds, const std::vector<char>& has_seed);
  /// One env step of every world: actions (M N k, row-major), then the outputs below.
  void step(const float* actions);

  // Outputs, row-major: per drone (M N), per world (M).
  std::vector<float> obs;         ///< M N D
  std::vector<float> final_obs;   ///< M N D: same_step autoreset, the last observation of an ended episode
  std::vector<double> reward;     ///< M N
  std::vector<char> terminated;   ///< M N: terminated at this step
  std::vector<char> truncated;    ///< M N: truncated at this step
  std::vector<char> active;       ///< M N: still flying in its episode (after this step)
  std::vector<double> distance;   ///< M N, m
  std::vector<char> crashed, out_of_bounds, hit_obstacle;  ///< M N, at this step
  std::vector<char> world_terminated, world_truncated;      ///< M: the episode ended at this step
  std::vector<char> was_reset;    ///< M: this call reset the world (next_step autoreset) instead of stepping it
  std::vector<double> time;       ///< M, s of episode time
  std::vector<long> steps;        ///< M, env steps into the episode
  std::vector<double> episode_return;  ///< M: the mean over drones of the returns of the episode so far (or just ended)

  const World& world(std::size_t m) const;
  World& mutable_world(std::size_t m);
  const SensorSystem* sensors(std::size_t m) const;
  /// The goal of drone i in world m, and the plant it flies with (randomised model).
  const Eigen::Vector3d& goal(std::size_t m, std::size_t i) const;
  const QuadrotorModel& plant(std::size_t m, std::size_t i) const;
  /// Sets goals (M N 3) from outside (a caller's own task).
  void set_goal(std::size_t m, std::size_t i, const Eigen::Vector3d& goal);

 private:
  struct Env;
  void reset_world(std::size_t m);
  void step_world(std::size_t m, const float* actions);
  void apply_actions(std::size_t m, const float* actions);
  void evaluate(std::size_t m, const float* actions);
  void write_observation(std::size_t m, float* out);

  const Scene* scene_;
  EnvTask task_;
  std::size_t drones_ = 0;
  int action_size_ = 0, obs_size_ = 0;
  std::vector<double> hover_;  ///< per drone: its nominal model's hover speed, rad/s (the actions' and observation's scale)
  std::vector<std::unique_ptr<Env>> worlds_;
  std::unique_ptr<ParallelFor> pool_;
};

}  // namespace dronesim
