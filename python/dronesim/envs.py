"""Gymnasium-convention environments on dronesim: HoverEnv, ReachEnv, and VectorEnv.

    env = dronesim.envs.HoverEnv(action_type="rotors")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

When `gymnasium` is importable the environments subclass gymnasium.Env and use its spaces (and
pass gymnasium.utils.env_checker.check_env); without it they work the same with the small Box
below. Gymnasium is not a Debian package, so nothing here needs it.

Observation, per drone (shape (13,) for one drone, (N, 13) for N): position minus goal (3, m),
velocity (3, m/s), attitude quaternion w, x, y, z (4), body rates (3, rad/s); float32.

Actions, each component in [-1, 1] (shape (4,) or (3,) per drone; (N, 4) / (N, 3) for N; clipped
and scaled in C++ by Simulation.apply_action, and observed by Simulation.observe, so that a step
costs little beyond the physics):
- "rotors": rotor speeds w_i = w_hover (1 + 0.05 a_i), the scaling of gym-pybullet-drones'
  RPM action (BaseAviary: HOVER_RPM * (1 + 0.05 * action)); applied to the motors directly.
- "ctbr": collective thrust T = m g (1 + 0.5 a_0) and body rates w_d = pi a_1..3 rad/s, flown by
  the body-rate loop of the external controller (controllers/controller.hpp).
- "target": a position target goal + bounds * a (m), flown by the model's cascaded controller.

Rewards (per drone, averaged over the drones):
- HoverEnv: -(distance to the goal, m) - 0.01 |body rates| (rad/s); the goal is the start.
- ReachEnv: 10 x (the distance gained toward the goal this step, m), and +1 while within
  0.1 m of it; the goal is drawn in a box of +-1 m around the start (+-0.5 m in z) at reset.
An episode terminates when a drone crashes (the simulator's flag: ground impact, divergence) or
leaves the bounds (farther than `bounds` m from its start on any axis, or below 5 cm), with a
reward of -10; it is truncated after `episode_seconds`.

Sensor observations: `observations=("state", "lidar", ...)` gives a Dict observation space, each
entry per drone (a leading axis of N for N drones) and sampled at the control rate:
- "state": the 13 numbers above;
- "range": (1,) m, a downward range finder (max 8 m; a miss reads 8);
- "lidar": (8 * 90,) m, an 8-channel lidar (-15..15 deg, 90 azimuths, max 10 m; a miss reads 10);
- "imu": (6,) specific force (m/s^2) and rates (rad/s), body frame, with BMI088-like noise;
- "rgb": (48, 64, 3) uint8 and "depth": (48, 64) float32 m (inf beyond 20 m), a forward camera.
ForestEnv: reach a goal 12 m away through a random forest of poles (scenes/forest.yaml's kind),
observing the lidar by default; touching a pole ends the episode (reward -10).
render() returns None unless render_mode is "rgb_array".
"""

import json
import math

import numpy as np

from . import _core

try:  # the Gymnasium path
    import gymnasium as _gym
    from gymnasium import spaces as _spaces

    _Env = _gym.Env
    Box = _spaces.Box
    HAVE_GYMNASIUM = True
except ImportError:  # the stand-alone path: the same shapes and bounds, no dependency
    HAVE_GYMNASIUM = False

    class _Env:
        metadata = {}
        np_random = None

        def reset(self, *, seed=None, options=None):
            if seed is not None or self.np_random is None:
                self.np_random = np.random.default_rng(seed)

        def close(self):
            pass

    class Box:
        """A box of shape `shape` with bounds low..high (gymnasium.spaces.Box, the parts used here)."""

        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            self.dtype = np.dtype(dtype)
            self.shape = tuple(shape) if shape is not None else np.shape(low)
            self.low = np.broadcast_to(np.asarray(low, self.dtype), self.shape).copy()
            self.high = np.broadcast_to(np.asarray(high, self.dtype), self.shape).copy()
            self._rng = np.random.default_rng(seed)

        def seed(self, seed=None):
            self._rng = np.random.default_rng(seed)
            return [seed]

        def sample(self):
            low = np.where(np.isfinite(self.low), self.low, -1.0)
            high = np.where(np.isfinite(self.high), self.high, 1.0)
            return self._rng.uniform(low, high).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        __contains__ = contains

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


ACTION_TYPES = ("rotors", "ctbr", "target")
OBS_SIZE = 13
OBSERVATIONS = ("state", "range", "lidar", "imu", "rgb", "depth")
LIDAR_SHAPE = (8, 90)
CAMERA_SIZE = (64, 48)

if HAVE_GYMNASIUM:
    Dict = _spaces.Dict
else:
    class Dict:
        """A dict of spaces (gymnasium.spaces.Dict, the parts used here)."""

        def __init__(self, spaces, seed=None):
            self.spaces = dict(spaces)

        def seed(self, seed=None):
            for k, sp in self.spaces.items():
                sp.seed(None if seed is None else seed + hash(k) % 1000)
            return [seed]

        def sample(self):
            return {k: sp.sample() for k, sp in self.spaces.items()}

        def contains(self, x):
            return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(sp.contains(x[k]) for k, sp in self.spaces.items())

        __contains__ = contains

        def __getitem__(self, k):
            return self.spaces[k]

        def __repr__(self):
            return "Dict(" + ", ".join(f"{k}: {sp!r}" for k, sp in self.spaces.items()) + ")"


def _sensor_yaml(kind, hz):
    """The scene's sensor entry behind an observation (its name is the observation's)."""
    return {
        "range": "{type: range, name: range, direction: [0, 0, -1], max_range: 8, rate_hz: %g}" % hz,
        "lidar": "{type: lidar, name: lidar, channels: %d, points_per_channel: %d, vertical_fov_deg: [-15, 15], max_range: 10, "
                 "rate_hz: %g}" % (LIDAR_SHAPE + (hz,)),
        "imu": "{type: imu, name: imu, rate_hz: %g, accel_noise_density: 2.0e-3, accel_random_walk: 3.0e-3, "
               "gyro_noise_density: 1.7e-4, gyro_random_walk: 2.0e-5}" % hz,
    }[kind]


class _DroneEnv(_Env):
    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, n_drones=1, action_type="rotors", model="crazyflie", physics_hz=500, control_hz=50,
                 episode_seconds=5.0, bounds=2.0, altitude=1.0, render_mode=None, render_size=(320, 240), observations=("state",)):
        observations = tuple(observations)
        if not observations or any(o not in OBSERVATIONS for o in observations) or len(set(observations)) != len(observations):
            raise ValueError(f"observations: expected distinct names from {OBSERVATIONS}, got {observations!r}")
        self.observations = observations
        if action_type not in ACTION_TYPES:
            raise ValueError(f"action_type: expected one of {ACTION_TYPES}, got {action_type!r}")
        if isinstance(n_drones, bool) or not isinstance(n_drones, int) or not 1 <= n_drones <= 1000:
            raise ValueError("n_drones: expected a whole number from 1 to 1000")
        for name, hz in (("physics_hz", physics_hz), ("control_hz", control_hz)):
            if isinstance(hz, bool) or not isinstance(hz, int) or not 1 <= hz <= 100000:
                raise ValueError(f"{name}: expected a whole number of Hz from 1 to 100000, got {hz!r}")
        if physics_hz % control_hz != 0:
            raise ValueError("control_hz: must divide physics_hz")
        for name, v, lo in (("episode_seconds", episode_seconds, 0.0), ("bounds", bounds, 0.0), ("altitude", altitude, 0.0)):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v) or not v > lo:
                raise ValueError(f"{name}: expected a finite positive number, got {v!r}")
        if not isinstance(model, str) or not model:
            raise ValueError(f"model: expected a model name or file as a str, got {model!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError("render_mode: only 'rgb_array'")
        self.n, self.action_type, self.model_name = n_drones, action_type, model
        self.physics_hz, self.control_hz = physics_hz, control_hz
        self.ticks_per_step = physics_hz // control_hz
        self.episode_seconds, self.bounds, self.altitude = float(episode_seconds), float(bounds), float(altitude)
        self.render_mode, self.render_size = render_mode, render_size
        self.sim = None
        a_dim = 3 if action_type == "target" else 4
        shape = lambda k: (k,) if n_drones == 1 else (n_drones, k)  # noqa: E731
        self.action_space = Box(-1.0, 1.0, shape(a_dim), np.float32)
        if observations == ("state",):
            self.observation_space = Box(-np.inf, np.inf, shape(OBS_SIZE), np.float32)
        else:
            lead = () if n_drones == 1 else (n_drones,)
            w, h = CAMERA_SIZE
            spaces = {
                "state": Box(-np.inf, np.inf, lead + (OBS_SIZE,), np.float32),
                "range": Box(0.0, 8.0, lead + (1,), np.float32),
                "lidar": Box(0.0, 10.0, lead + (LIDAR_SHAPE[0] * LIDAR_SHAPE[1],), np.float32),
                "imu": Box(-np.inf, np.inf, lead + (6,), np.float32),
                "rgb": Box(0, 255, lead + (h, w, 3), np.uint8),
                "depth": Box(0.0, np.inf, lead + (h, w), np.float32),
            }
            self.observation_space = Dict({k: spaces[k] for k in observations})
        self.start = np.array([[1.0 * i, 0.0, self.altitude] for i in range(n_drones)])
        self.goal = self.start.copy()

    # --- the scene --------------------------------------------------------------------------
    def _controller(self):
        # Every loop at the physics rate (the outer position loop at half of it), so that any
        # physics_hz works with the model's gains.
        hz = self.physics_hz
        if self.action_type in ("rotors", "ctbr"):
            return "{type: external, input: %s, rate_hz: %d, position_rate_hz: %d}" % (self.action_type, hz, hz)
        return "{type: cascaded, rate_hz: %d, position_rate_hz: %g}" % (hz, hz / 2 if hz % 2 == 0 else hz)

    def _scene_text(self, starts):
        lines = [f"name: {type(self).__name__.lower()}", f"duration: {self.episode_seconds}",
                 f"world: {{physics_hz: {self.physics_hz}, gravity: 9.81, ground: true, log_hz: {self.control_hz}}}",
                 "drones:"]
        sensors = [_sensor_yaml(k, self.control_hz) for k in self.observations if k in ("range", "lidar", "imu")]
        if "rgb" in self.observations or "depth" in self.observations:
            channels = ", ".join(k for k in ("rgb", "depth") if k in self.observations)
            sensors.append("{type: camera, name: camera, size: [%d, %d], fov_deg: 75, rate_hz: %g, position: [0.05, 0, 0], "
                           "channels: [%s], near: 0.05, far: 20}" % (CAMERA_SIZE + (self.control_hz, channels)))
        extra = f", sensors: [{', '.join(sensors)}]" if sensors else ""
        for i, p in enumerate(starts):
            # The model as one quoted scalar (JSON's string is YAML's): never pasted into the text.
            lines.append(f"  - {{name: d{i}, model: {json.dumps(self.model_name)}, position: [{p[0]!r}, {p[1]!r}, {p[2]!r}], "
                         f"controller: {self._controller()}{extra}}}")
        return "\n".join(lines) + "\n" + self._world_text()

    def _world_text(self):
        return ""

    def _observation(self, obs):
        """The observation as the space has it: the state array, or a dict with the sensors."""
        if self.observations == ("state",):
            return obs[0] if self.n == 1 else obs
        readings = self.sim.sensors()
        out = {}
        for k in self.observations:
            if k == "state":
                v = obs
            else:
                per = []
                for name in self.sim.drone_names:
                    r = readings[name]["camera" if k in ("rgb", "depth") else k]
                    per.append(np.array([r["range"]], np.float32) if k == "range" else
                               r["ranges"].reshape(-1) if k == "lidar" else
                               r["imu"].astype(np.float32) if k == "imu" else r[k])
                v = np.stack(per)
            out[k] = v[0] if self.n == 1 else v
        return out

    def _new_goal(self):
        return self.start.copy()

    # --- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        rng = self.np_random
        starts = self.start + rng.uniform(-0.02, 0.02, size=self.start.shape)  # a small random start
        if self.sim is not None:
            self.sim.close()
        from . import Simulation, SOURCE_ROOT
        import os
        self.sim = Simulation(os.path.join(SOURCE_ROOT, "scenes", "_env.yaml"), seed=int(rng.integers(0, 2**31)),
                              text=self._scene_text(starts))
        self.goal = self._new_goal()
        self.steps = 0
        obs, self._last_distance, _, _ = self.sim.observe(self.goal, self.start, self.bounds, 0.05)
        return self._observation(obs), {"time": self.sim.time, "distance": self._last_distance}

    def _apply(self, action):
        # Checked (shape, finite), clipped and scaled as documented above, in C++.
        self.sim.apply_action(self.action_type, action, self.goal, self.bounds)

    def step(self, action):
        if self.sim is None:
            raise RuntimeError("call reset() before step()")
        self._apply(action)
        self.sim.step(self.ticks_per_step)
        return self._finish_step()

    def _finish_step(self):
        self.steps += 1
        obs, d, out, crashed = self.sim.observe(self.goal, self.start, self.bounds, 0.05)
        reward = float(self._rewards(obs, d).sum()) / self.n
        self._last_distance = d
        hit = self._hit()
        terminated = crashed or out or hit
        if terminated:
            reward = -10.0
        time = self.sim.time
        truncated = not terminated and time >= self.episode_seconds - 1e-9
        info = {"time": time, "distance": d, "crashed": crashed, "out_of_bounds": out, "hit_obstacle": hit}
        return self._observation(obs), reward, terminated, truncated, info

    def _hit(self):
        return False

    def render(self):
        if self.sim is None or self.render_mode is None:
            return None
        return self.sim.render(self.render_size)

    def close(self):
        if self.sim is not None:
            self.sim.close()
            self.sim = None

    # --- observation and reward -------------------------------------------------------------

class HoverEnv(_DroneEnv):
    """Hold the start position (1 m up): reward -(distance) - 0.01 |body rates|."""

    def _rewards(self, obs, d):
        w = obs[:, 10:13]
        return -d - 0.01 * np.sqrt((w * w).sum(axis=1, dtype=np.float64))


class ReachEnv(_DroneEnv):
    """Fly to a goal drawn at reset within +-1 m (x, y) and +-0.5 m (z) of the start: reward
    10 x (distance gained), +1 while within 0.1 m."""

    def _new_goal(self):
        offset = self.np_random.uniform([-1.0, -1.0, -0.5], [1.0, 1.0, 0.5], size=self.start.shape)
        return self.start + offset

    def _rewards(self, obs, d):
        return 10.0 * (self._last_distance - d) + (d < 0.1)


class VisionReachEnv(ReachEnv):
    """ReachEnv seen through the drone's own sensors: a forward 64 x 48 RGB + depth camera and
    the IMU (a Dict observation: "rgb", "depth", "imu", and "state" unless left out)."""

    def __init__(self, observations=("state", "rgb", "depth", "imu"), **kwargs):
        super().__init__(observations=observations, **kwargs)


class ForestEnv(ReachEnv):
    """Reach a goal 12 m ahead through a random forest of 30 poles (a new forest each reset):
    ReachEnv's reward; touching a pole ends the episode with -10. Observes the lidar by default."""

    def __init__(self, observations=("state", "lidar"), episode_seconds=20.0, **kwargs):
        kwargs.setdefault("action_type", "target")
        kwargs.setdefault("bounds", 14.0)
        super().__init__(observations=observations, episode_seconds=episode_seconds, **kwargs)
        self.start = np.array([[-6.0 + 1.0 * i, 0.0, self.altitude] for i in range(self.n)])

    def _new_goal(self):
        return self.start + np.array([12.0, 0.0, 0.0])

    def _world_text(self):
        # Poles between the start and the goal, kept 1.2 m from both; seeded by the episode's rng.
        seed = int(self.np_random.integers(0, 2**31))
        return ("obstacles:\n  - {name: tree, shape: cylinder, radius: 0.15, height: 4, count: 30, layout: random, "
                "box: {min: [-4, -5, 0], max: [4, 5, 0]}, spacing: 1.2, seed: %d}\n" % seed)

    def _hit(self):
        return bool(np.any(self.sim.state()["obstacle_collisions"] > 0))


class VectorEnv:
    """M independent environments (each its own world) stepped in one call: the actions are
    applied, then dronesim.step_many steps every world with the GIL released, then the
    observations are gathered. Ended episodes reset at once (their last observation is in
    info["final_observation"][i]), as Gymnasium's vector environments do with same-step reset."""

    def __init__(self, env_class, num_envs, **kwargs):
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
            raise ValueError("num_envs: expected a whole number, at least 1")
        self.envs = [env_class(**kwargs) for _ in range(num_envs)]
        self.num_envs = num_envs
        self.single_action_space = self.envs[0].action_space
        self.single_observation_space = self.envs[0].observation_space

    def reset(self, *, seed=None, options=None):
        obs, infos = [], []
        for i, e in enumerate(self.envs):
            o, info = e.reset(seed=None if seed is None else seed + i, options=options)
            obs.append(o)
            infos.append(info)
        return np.stack(obs), infos

    def step(self, actions):
        if any(e.sim is None for e in self.envs):
            raise RuntimeError("step: call reset() first")
        actions = np.asarray(actions)
        if actions.shape != (self.num_envs,) + self.single_action_space.shape:
            raise ValueError(f"actions: expected shape {(self.num_envs,) + self.single_action_space.shape}, got {actions.shape}")
        for e, a in zip(self.envs, actions):
            e._apply(a)
        _core.step_many([e.sim for e in self.envs], self.envs[0].ticks_per_step)
        obs, rewards, terms, truncs, infos = [], [], [], [], []
        for e in self.envs:
            o, r, te, tr, info = e._finish_step()
            if te or tr:
                info["final_observation"] = o
                o, _ = e.reset()
            obs.append(o)
            rewards.append(r)
            terms.append(te)
            truncs.append(tr)
            infos.append(info)
        return np.stack(obs), np.array(rewards), np.array(terms), np.array(truncs), infos

    def close(self):
        for e in self.envs:
            e.close()
