// The learning environments' batched core (engine/env_core.hpp): bit-identical whatever the
// thread count, resets in place equal to a fresh build, the reward's bounds, randomised plants,
// next-step autoreset and per-drone terminations.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "engine/env_core.hpp"
#include "engine/random.hpp"
#include "support.hpp"

namespace dronesim {
namespace {

Scene env_scene(int drones, const std::string& controller = "{type: external, input: rotors, rate_hz: 240, position_rate_hz: 240}", double spacing = 1.0) {
  std::string text = "name: env\nduration: 100\nworld: {physics_hz: 240, gravity: 9.81, ground: true, log_hz: 48}\ndrones:\n";
  for (int i = 0; i < drones; ++i) {
    text += "  - {name: d" + std::to_string(i) + ", model: crazyflie, position: [" + std::to_string(spacing * i) +
            ", 0, 1], controller: " + controller + "}\n";
  }
  return load_scene(YAML::Load(text), test::source_path("scenes/_env.yaml"));
}

/// Random actions in [-1.2, 1.2] (some clipped), the same for every run of one seed.
std::vector<float> actions(std::size_t n, SplitMix64& rng) {
  std::vector<float> a(n);
  for (float& x : a) x = static_cast<float>(2.4 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.2);
  return a;
}

struct Trace {
  std::vector<float> obs;
  std::vector<double> reward;
  std::vector<char> done;
};

Trace run(const Scene& scene, EnvTask task, std::size_t worlds, unsigned threads, int steps, std::uint64_t seed) {
  EnvBatch env(scene, task, worlds, threads);
  std::vector<std::uint64_t> seeds(worlds);
  for (std::size_t m = 0; m < worlds; ++m) seeds[m] = seed + m;
  env.reset({}, seeds, std::vector<char>(worlds, 1));
  SplitMix64 rng{seed};
  Trace t;
  for (int k = 0; k < steps; ++k) {
    env.step(actions(worlds * env.drones() * static_cast<std::size_t>(task.action_size()), rng).data());
    t.obs.insert(t.obs.end(), env.obs.begin(), env.obs.end());
    t.reward.insert(t.reward.end(), env.reward.begin(), env.reward.end());
    t.done.insert(t.done.end(), env.world_terminated.begin(), env.world_terminated.end());
  }
  return t;
}

TEST(EnvCore, BitIdenticalWhateverTheThreadCount) {
  const Scene scene = env_scene(2);
  EnvTask task;
  task.ticks_per_step = 5;
  task.max_steps = 60;
  task.mass = task.thrust_coefficient = 0.1;
  task.wind = 2.0;
  task.push_probability = 0.05;
  task.push_force = 0.05;
  task.observe_rotors = true;
  task.action_history = 2;
  task.neighbours = 1;
  const Trace one = run(scene, task, 7, 1, 200, 11);
  const Trace two = run(scene, task, 7, 2, 200, 11);
  const Trace three = run(scene, task, 7, 3, 200, 11);
  ASSERT_FALSE(one.obs.empty());
  EXPECT_EQ(one.obs, two.obs);
  EXPECT_EQ(one.reward, two.reward);
  EXPECT_EQ(one.obs, three.obs);
  EXPECT_EQ(one.done, three.done);
  // Episodes ended and were reset on the way (random actions do not fly for 200 steps).
  EXPECT_GT(std::count(one.done.begin(), one.done.end(), 1), 7);
  // And a world's results do not depend on its index or on the others: world 0 of seed 12 is
  // world 1 of seed 11 when the actions are the same... so compare against a lone world instead.
  const Trace lone = run(scene, task, 1, 1, 1, 11);
  EXPECT_TRUE(std::equal(lone.obs.begin(), lone.obs.end(), one.obs.begin()));
}

TEST(EnvCore, AResetInPlaceGivesTheEpisodeAFreshBuildGives) {
  // Three drones 0.2 m apart: they touch, so Bullet's cached contacts matter.
  const Scene scene = env_scene(3, "{type: external, input: rotors, rate_hz: 240, position_rate_hz: 240}", 0.2);
  EnvTask task;
  task.ticks_per_step = 5;
  task.max_steps = 1000;
  task.bounds = 50;
  task.reward.collision = 0.5;
  EnvBatch fresh(scene, task, 1, 1);
  EnvBatch used(scene, task, 1, 1);
  SplitMix64 noise{3};
  // `used` flies three episodes of random actions first.
  for (int e = 0; e < 3; ++e) {
    used.reset({}, {100u + static_cast<unsigned>(e)}, {1});
    for (int k = 0; k < 80; ++k) used.step(actions(3 * 4, noise).data());
  }
  fresh.reset({}, {7}, {1});
  used.reset({}, {7}, {1});
  EXPECT_EQ(fresh.obs, used.obs);
  SplitMix64 a{5}, b{5};
  int bumps = 0;
  for (int k = 0; k < 120; ++k) {
    fresh.step(actions(3 * 4, a).data());
    used.step(actions(3 * 4, b).data());
    ASSERT_EQ(fresh.obs, used.obs) << "step " << k;
    ASSERT_EQ(fresh.reward, used.reward) << "step " << k;
    bumps += fresh.world(0).drone(0).collisions + fresh.world(0).drone(1).collisions;
  }
  EXPECT_GT(bumps, 0);  // the drones did touch
}

TEST(EnvCore, StepsSurvivedAreWorthZeroToAliveAndEndingCostsTheCrashPenalty) {
  const Scene scene = env_scene(1);
  EnvTask task;
  task.ticks_per_step = 5;
  task.max_steps = 100;
  EnvBatch env(scene, task, 16, 1);
  env.reset({}, std::vector<std::uint64_t>(16, 0), {});
  SplitMix64 rng{1};
  int terminal = 0, flying = 0;
  for (int k = 0; k < 300; ++k) {
    env.step(actions(16 * 4, rng).data());
    for (std::size_t m = 0; m < 16; ++m) {
      if (env.was_reset[m]) {
        EXPECT_EQ(env.reward[m], 0.0);  // the next-step reset: no reward, no flags
        EXPECT_FALSE(env.terminated[m] || env.truncated[m] || env.world_terminated[m]);
      } else if (env.terminated[m]) {
        EXPECT_EQ(env.reward[m], -task.reward.crash);
        EXPECT_TRUE(env.world_terminated[m]);
        ++terminal;
      } else {
        EXPECT_GE(env.reward[m], 0.0);
        EXPECT_LE(env.reward[m], task.reward.alive);
        ++flying;
      }
    }
  }
  EXPECT_GT(terminal, 10);
  EXPECT_GT(flying, 1000);
}

TEST(EnvCore, TheBodyFliesTheRandomisedPlantAndTheActionsTheNominalModel) {
  const Scene scene = env_scene(1);
  EnvTask task;
  task.ticks_per_step = 24;
  task.max_steps = 10;
  task.bounds = 100;
  task.floor = -100;
  task.start_position = task.start_velocity = task.start_attitude = task.start_rates = 0.0;
  task.mass = 0.3;
  EnvBatch env(scene, task, 40, 1);
  std::vector<std::uint64_t> seeds(40);
  for (std::size_t m = 0; m < 40; ++m) seeds[m] = m;
  env.reset({}, seeds, std::vector<char>(40, 1));
  const double nominal = scene.drones[0].model->mass;
  double lo = 1e9, hi = 0;
  for (std::size_t m = 0; m < 40; ++m) {
    lo = std::min(lo, env.plant(m, 0).mass);
    hi = std::max(hi, env.plant(m, 0).mass);
  }
  EXPECT_GE(lo, 0.7 * nominal);
  EXPECT_LE(hi, 1.3 * nominal);
  EXPECT_LT(lo, 0.85 * nominal);
  EXPECT_GT(hi, 1.15 * nominal);
  // Zero action = the nominal hover speed: heavier plants sink, lighter ones climb.
  std::vector<float> zero(40 * 4, 0.0f);
  env.step(zero.data());
  env.step(zero.data());
  for (std::size_t m = 0; m < 40; ++m) {
    const double dz = env.world(m).drone(0).quad->state().p_W.z() - 1.0;
    const double extra = env.plant(m, 0).mass / nominal - 1.0;
    if (std::abs(extra) > 0.02) {
      EXPECT_LT(dz * extra, 0.0) << "world " << m;
    }
  }
}

TEST(EnvCore, ACrashedDroneLeavesAndTheOthersFlyOn) {
  const Scene scene = env_scene(3);
  EnvTask task;
  task.ticks_per_step = 5;
  task.max_steps = 200;
  task.any_done = false;
  task.autoreset = EnvTask::Autoreset::disabled;
  task.start_position = task.start_velocity = task.start_attitude = task.start_rates = 0.0;
  EnvBatch env(scene, task, 1, 1);
  env.reset({}, {1}, {1});
  // Drone 1's rotors at 95 % of hover: it sinks out; drones 0 and 2 hold hover speed.
  std::vector<float> a(3 * 4, 0.0f);
  for (int j = 0; j < 4; ++j) a[4 + j] = -1.0f;
  int ended_at = -1;
  for (int k = 0; k < 200 && ended_at < 0; ++k) {
    env.step(a.data());
    if (env.terminated[1]) ended_at = k;
  }
  ASSERT_GE(ended_at, 0);
  EXPECT_FALSE(env.world_terminated[0]);
  EXPECT_TRUE(env.active[0] && !env.active[1] && env.active[2]);
  env.step(a.data());
  EXPECT_EQ(env.reward[1], 0.0);  // gone: no more reward
  EXPECT_GT(env.reward[0], 0.5);
}

TEST(EnvCore, SameStepAutoresetKeepsTheEndedEpisodesLastObservation) {
  const Scene scene = env_scene(1);
  EnvTask task;
  task.ticks_per_step = 5;
  task.max_steps = 3;
  task.autoreset = EnvTask::Autoreset::same_step;
  EnvBatch env(scene, task, 2, 1);
  env.reset({}, {1, 2}, {1, 1});
  std::vector<float> zero(2 * 4, 0.0f);
  env.step(zero.data());
  env.step(zero.data());
  const std::vector<float> before = env.obs;
  env.step(zero.data());
  EXPECT_TRUE(env.world_truncated[0] && env.world_truncated[1]);
  EXPECT_EQ(env.steps[0], 3);
  EXPECT_NE(env.obs, env.final_obs);  // the new episode's first observation, and the old one's last
  EXPECT_NE(env.final_obs, before);
  env.step(zero.data());
  EXPECT_EQ(env.steps[0], 1);
}

TEST(EnvCore, ABadTaskIsRefusedWithItsField) {
  const Scene scene = env_scene(1);
  EnvTask task;
  task.action = EnvTask::Action::ctbr;
  EXPECT_NE(check_task(task, scene).find("input: ctbr"), std::string::npos);
  task.action = EnvTask::Action::target;
  EXPECT_NE(check_task(task, scene).find("position controller"), std::string::npos);
  task.action = EnvTask::Action::rotors;
  task.mass = 2.0;
  EXPECT_EQ(check_task(task, scene).rfind("mass:", 0), 0u);
  task.mass = 0.0;
  task.start_rates = std::nan("");
  EXPECT_EQ(check_task(task, scene).rfind("start_rates:", 0), 0u);
  EXPECT_THROW(EnvBatch(scene, task, 1, 1), std::invalid_argument);
}

}  // namespace
}  // namespace dronesim
