#!/usr/bin/env python3
"""The learning environments' speed, in one run, as ratios to a floor measured beside them: 48 Hz
control over 240 Hz physics (gym-pybullet-drones' HoverAviary rates), one Crazyflie per world,
rotor actions. Every figure is the median of --repeats rounds, the cases interleaved round by round
so that a drift in the machine's speed falls on all alike.

  floor                 5 raw Bullet steps of one bare body with four forces (dronesim._core._raw_bullet_seconds)
  core                  dronesim._core.EnvBatch.step, per env step (M worlds per call), 1 and 2 threads
  VectorEnv             the Python vector env over the core (infos and all), zero actions (no resets)
  with resets           the same with random actions: episodes end every ~0.5 s and reset in place
  reset                 one world's reset, in env steps
  before (this run)     the environments as they were before the core: one Simulation per env built
                        from YAML at each reset, apply_action + step_many + observe per step
Usage: PYTHONPATH=build/python python3 bench/bench_envs.py [--steps 400] [--repeats 5]
"""
import argparse
import os
import statistics
import time

import numpy as np

import dronesim
from dronesim import _core, envs

COMMON = dict(physics_hz=240, control_hz=48, bounds=1e3, episode_seconds=1e5)


def timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def core_step_us(M, threads, steps):
    vec = envs.VectorEnv(envs.HoverEnv, M, threads=threads, **COMMON)
    vec.reset(seed=0)
    a = np.zeros((M, 1, 4), np.float32)
    core = vec.core
    return 1e6 * timed(lambda: [core.step(a) for _ in range(steps)]) / (steps * M)


def vector_rate(M, steps, random_actions):
    kw = dict(COMMON)
    if random_actions:
        kw.update(bounds=2.0, episode_seconds=5.0)
    vec = envs.VectorEnv(envs.HoverEnv, M, threads=1, **kw)
    vec.reset(seed=0)
    rng = np.random.default_rng(0)
    acts = [rng.uniform(-1, 1, (M, 4)).astype(np.float32) if random_actions else np.zeros((M, 4), np.float32) for _ in range(16)]
    ended = [0]

    def run():
        for k in range(steps):
            _, _, te, tr, _ = vec.step(acts[k % 16])
            ended[0] += int((te | tr).sum())
    return steps * M / timed(run), ended[0]


def reset_in_env_steps(steps):
    env = envs.HoverEnv(**COMMON)
    env.reset(seed=0)
    core = env.core
    a = np.zeros((1, 1, 4), np.float32)
    step_s = timed(lambda: [core.step(a) for _ in range(steps)]) / steps
    reset_s = timed(lambda: [core.reset([k]) for k in range(steps)]) / steps
    return reset_s / step_s, reset_s


class Before:
    """The environments before the batched core, as main had them (python/dronesim/envs.py at
    d892172), through the Simulation API they used: a reset builds a Simulation from the scene's
    YAML; a step is apply_action per env, step_many over the worlds, then per env observe, the
    reward and the info dict in Python, and the observations stacked."""

    def __init__(self, M):
        self.template = envs.HoverEnv(**COMMON)
        self.text = self.template._scene_text()
        self.path = os.path.join(dronesim.SOURCE_ROOT, "scenes", "_env.yaml")
        self.goal = self.template.start.copy()
        self.sims = [self.new(i) for i in range(M)]

    def new(self, seed):
        sim = dronesim.Simulation(self.path, seed=seed, text=self.text)
        sim.observe(self.goal, self.goal, 1e3, 0.05)  # the first observation, as reset() took it
        return sim

    def step(self, actions):
        for s, a in zip(self.sims, actions):
            s.apply_action("rotors", a, self.goal, 1e3)
        _core.step_many(self.sims, 5)
        obs, rewards, terms, truncs, infos = [], [], [], [], []
        for s in self.sims:
            o, d, out, crashed = s.observe(self.goal, self.goal, 1e3, 0.05)
            w = o[:, 10:13]
            reward = float((-d - 0.01 * np.sqrt((w * w).sum(axis=1, dtype=np.float64))).sum())
            terminated = crashed or out
            time_now = s.time
            infos.append({"time": time_now, "distance": d, "crashed": crashed, "out_of_bounds": out, "hit_obstacle": False})
            obs.append(o[0])
            rewards.append(reward)
            terms.append(terminated)
            truncs.append(not terminated and time_now >= 1e5)
        return np.stack(obs), np.array(rewards), np.array(terms), np.array(truncs), infos


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    S = args.steps
    rows = {k: [] for k in ("floor", "core1", "core64", "core64x2", "vec64", "vec64_resets", "resets_per_step", "reset_steps",
                            "reset_ms", "before64", "before_reset_ms")}
    for _ in range(args.repeats):
        rows["floor"].append(1e6 * _core._raw_bullet_seconds(5 * S * 16, 1.0 / 240) / (S * 16))
        rows["core1"].append(core_step_us(1, 1, S * 16))
        rows["core64"].append(core_step_us(64, 1, S))
        rows["core64x2"].append(core_step_us(64, 2, S))
        rows["vec64"].append(vector_rate(64, S, False)[0])
        rate, ended = vector_rate(64, S, True)
        rows["vec64_resets"].append(rate)
        rows["resets_per_step"].append(ended / (S * 64))
        steps, seconds = reset_in_env_steps(S * 4)
        rows["reset_steps"].append(steps)
        rows["reset_ms"].append(1e3 * seconds)
        before = Before(64)
        a = np.zeros((64, 4), np.float32)
        rows["before64"].append(S * 64 / timed(lambda: [before.step(a) for _ in range(S)]))
        rows["before_reset_ms"].append(1e3 * timed(lambda: [before.new(k) for k in range(20)]) / 20)
    m = {k: statistics.median(v) for k, v in rows.items()}
    print(f"| case (48 Hz control, 240 Hz physics, 1 Crazyflie a world) | figure | ratio |")
    print("|---|---|---|")
    print(f"| floor: 5 raw Bullet steps of one body | {m['floor']:.2f} µs | 1 |")
    print(f"| core, 1 world per call, per env step | {m['core1']:.2f} µs | {m['core1'] / m['floor']:.2f} × floor |")
    print(f"| core, 64 worlds per call, 1 thread, per env step | {m['core64']:.2f} µs | {m['core64'] / m['floor']:.2f} × floor |")
    print(f"| core, 64 worlds, 2 threads | {m['core64x2']:.2f} µs | {m['core64'] / m['core64x2']:.2f} × 1 thread |")
    print(f"| VectorEnv(HoverEnv, 64), zero actions (no resets) | {m['vec64']:,.0f} env steps/s | |")
    print(f"| the same, random actions ({m['resets_per_step'] * 100:.1f} % of steps end an episode) | "
          f"{m['vec64_resets']:,.0f} env steps/s | {m['vec64_resets'] / m['vec64']:.2f} × no resets |")
    print(f"| reset of one world (in place) | {m['reset_ms'] * 1e3:.1f} µs | {m['reset_steps']:.2f} env steps |")
    print(f"| before: 64 Simulations, apply_action + step_many + observe | {m['before64']:,.0f} env steps/s | "
          f"{m['vec64'] / m['before64']:.1f} × faster now |")
    print(f"| before: a reset (a Simulation built from YAML) | {m['before_reset_ms']:.2f} ms | "
          f"{m['before_reset_ms'] / m['reset_ms']:.0f} × a reset now |")


if __name__ == "__main__":
    main()
