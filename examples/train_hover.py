#!/usr/bin/env python3
"""Learns to hover the Crazyflie on rotor-speed actions with augmented random search (Mania, Guy
and Recht 2018, "Simple random search provides a competitive approach to reinforcement learning",
ARS V2-t) over a linear policy a = clip(W (obs - mu) / sigma + b, -1, 1) (mu, sigma: the running
mean and deviation of the observations seen in training), using nothing beyond numpy and the
batched core: every candidate of a generation flies in its own world of one VectorEnv, all
stepped in one C++ call per env step.

Each generation draws `directions` perturbations d_k of the policy, flies theta + nu d_k and
theta - nu d_k on the same start states (common random numbers), and moves theta along the best
`top` of them: theta += alpha / (top sigma_R) sum_k (R+_k - R-_k) d_k.

At the end it compares, on held-out start states (seeds the training never saw):
  - the zero action (every rotor at the hover speed),
  - the built-in cascaded PID holding the goal (action_type="target" with a = 0),
  - the learnt policy.
Usage: PYTHONPATH=build/python python3 examples/train_hover.py [--generations 60] [--curve curve.csv]
"""
import argparse
import time

import numpy as np

from dronesim import envs


def make(num_envs, **kwargs):
    # Autoreset off: each world flies one episode from reset to its end; after it ends its
    # rewards are 0, so the sum over the steps is the episode's return.
    return envs.VectorEnv(envs.HoverEnv, num_envs, autoreset_mode="disabled", **kwargs)


class Stats:
    """Running mean and variance of the observations (Welford, batched)."""

    def __init__(self, d):
        self.n, self.mean, self.m2 = 0, np.zeros(d), np.zeros(d)

    def add(self, x):
        n, mean = len(x), x.mean(axis=0)
        delta = mean - self.mean
        total = self.n + n
        self.m2 += ((x - mean) ** 2).sum(axis=0) + delta ** 2 * self.n * n / total
        self.mean += delta * n / total
        self.n = total

    def std(self):
        return np.sqrt(self.m2 / max(1, self.n - 1)) + 1e-2


def returns(vec, seeds, policy, stats=None):
    """The returns of one episode per world from the given seeds; policy(obs (M, D)) -> (M, k).
    With stats, the observations of the worlds still flying are added to them."""
    obs, _ = vec.reset(seed=list(seeds))
    total = np.zeros(vec.num_envs)
    alive = np.ones(vec.num_envs, bool)
    while alive.any():
        if stats is not None:
            stats.add(obs[alive].astype(np.float64))
        obs, r, term, trunc, _ = vec.step(policy(obs))
        total += r * alive
        alive &= ~(term | trunc)
    return total


def linear(theta, mean, std):
    """theta (M, k, D + 1): world m's policy a = clip(W (obs - mean) / std + b)."""
    def act(obs):
        a = np.einsum("mkd,md->mk", theta[:, :, :-1], (obs - mean) / std) + theta[:, :, -1]
        return np.clip(a, -1.0, 1.0).astype(np.float32)
    return act


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--generations", type=int, default=400)
    ap.add_argument("--action", default="ctbr", choices=["rotors", "ctbr"],
                    help="rotors: +-5 %% of the hover speed (gym-pybullet-drones' RPM); ctbr: thrust and body rates")
    ap.add_argument("--directions", type=int, default=16, help="perturbations per generation (2 worlds each)")
    ap.add_argument("--top", type=int, default=8, help="best directions used in the update")
    ap.add_argument("--episodes", type=int, default=2, help="start states each candidate flies per generation")
    ap.add_argument("--step-size", type=float, default=0.02)
    ap.add_argument("--noise", type=float, default=0.03)
    ap.add_argument("--eval-episodes", type=int, default=32)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--save", help="write the learnt policy (theta, mean, std) to this .npz")
    ap.add_argument("--curve", help="write the learning curve (generation, seconds, mean return) as CSV")
    args = ap.parse_args()

    rng = np.random.default_rng(args.seed)
    P, E = args.directions, args.episodes
    kwargs = dict(observe_rotors=True, action_type=args.action)
    train = make(2 * P * E, **kwargs)
    k, D = train.single_action_space.shape[0], train.single_observation_space.shape[0]
    theta = np.zeros((k, D + 1))
    stats = Stats(D)
    mean, std = np.zeros(D), np.ones(D)
    t0 = time.perf_counter()
    curve = []
    for gen in range(args.generations):
        # Noise and step size fall linearly to a third by the end: coarse search first, then fine.
        anneal = 1.0 - (2.0 / 3.0) * gen / max(1, args.generations - 1)
        noise, step_size = args.noise * anneal, args.step_size * anneal
        delta = rng.standard_normal((P, k, D + 1))
        # World layout: [+d_0 .. +d_P-1, -d_0 .. -d_P-1], each repeated for E start states.
        cand = np.concatenate([theta + noise * delta, theta - noise * delta])
        thetas = np.repeat(cand, E, axis=0)
        seeds = np.tile(rng.integers(0, 2**31, E), 2 * P)
        R = returns(train, seeds, linear(thetas, mean, std), stats).reshape(2 * P, E).mean(axis=1)
        mean, std = stats.mean.copy(), stats.std()  # for the next generation (V2)
        plus, minus = R[:P], R[P:]
        best = np.argsort(-np.maximum(plus, minus))[:args.top]
        sigma = np.concatenate([plus[best], minus[best]]).std() + 1e-8
        theta = theta + step_size / (args.top * sigma) * np.einsum("p,pkd->kd", plus[best] - minus[best], delta[best])
        curve.append((gen + 1, time.perf_counter() - t0, float(R.mean())))
        if gen % 10 == 0 or gen == args.generations - 1:
            print(f"generation {gen + 1:3d}  {curve[-1][1]:6.1f} s  mean return {R.mean():7.2f}  best {R.max():7.2f}", flush=True)
    if args.curve:
        with open(args.curve, "w") as f:
            f.write("generation,seconds,mean_return\n")
            f.writelines(f"{g},{s:.3f},{r:.4f}\n" for g, s, r in curve)

    if args.save:
        np.savez(args.save, theta=theta, mean=mean, std=std)

    # Held-out start states: seeds above any the training drew.
    seeds = [2**31 + i for i in range(args.eval_episodes)]
    test = make(args.eval_episodes, **kwargs)
    zero = returns(test, seeds, lambda obs: np.zeros((len(obs), k), np.float32)).mean()
    learnt = returns(test, seeds, linear(np.repeat(theta[None], args.eval_episodes, axis=0), mean, std)).mean()
    pid_env = make(args.eval_episodes, action_type="target")
    pid = returns(pid_env, seeds, lambda obs: np.zeros((len(obs), 3), np.float32)).mean()
    print(f"held-out return over {args.eval_episodes} episodes (max {test.env.max_steps}): zero action {zero:.2f}, "
          f"built-in PID {pid:.2f}, learnt {learnt:.2f}")
    print(f"learnt beats zero action: {learnt > zero}; learnt >= PID: {learnt >= pid}")


if __name__ == "__main__":
    main()
