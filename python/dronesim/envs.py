"""Learning environments on dronesim, with Gymnasium's conventions: HoverEnv, ReachEnv, ForestEnv,
VisionReachEnv, their vector form VectorEnv, and a multi-agent ParallelEnv (PettingZoo's API).

    env = dronesim.envs.HoverEnv(action_type="rotors")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    vec = dronesim.envs.VectorEnv(dronesim.envs.HoverEnv, 64)        # 64 worlds, stepped in C++
    obs, infos = vec.reset(seed=0)                                   # obs (64, 13)

Every environment runs on the batched core (engine/env_core.hpp, dronesim._core.EnvBatch): M
worlds stepped in one C++ call with the GIL released, over threads, with resets in place (no
rebuild). When `gymnasium` is importable the classes subclass gymnasium.Env / gymnasium.vector.VectorEnv
and use its spaces; without it the same API stands alone (Gymnasium is not a Debian package).
`register()` (called on import) gives the ids dronesim/Hover-v0, dronesim/Reach-v0,
dronesim/Forest-v0 and dronesim/VisionReach-v0 to gymnasium.make, or to dronesim.envs.make.

Observation per drone, float32 (shape (D,) for one drone, (N, D) for N):
  p - goal (3, m), v (3, m/s), q_WB w, x, y, z (4), body rates (3, rad/s);
  observe_rotors=True: + (w_i / w_hover - 1) / 0.05 (4): the rotor speeds, on the rotors action's scale.
      The motors lag (Crazyflie: tau = 72 ms): without this or action_history the
      observation does not hold the motors' state;
  action_history=H: + the last H actions, newest first (H k, zeros after a reset);
  neighbours=K: + the K nearest other drones still flying, p_j - p_i (3) and v_j - v_i (3) each.

Actions, each component in [-1, 1] (clipped; the nominal model's hover speed w_hover and mass m):
  "rotors" (4): w_i = w_hover (1 + 0.05 a_i), as gym-pybullet-drones' RPM action;
  "thrust" (1): all four w_i = w_hover (1 + 0.05 a), its ONE_D_RPM;
  "ctbr" (4): thrust T = m g (1 + 0.5 a_0), body rates pi a_1..3 rad/s, flown by the body-rate loop;
  "target" (3): a position target goal + bounds a (m), flown by the model's cascaded controller;
  "velocity" (3): a velocity v_d = max_speed a (m/s, default 1) at the current position, through the
      cascaded controller (its VEL action).

Rewards of a drone at a step it survives (d: distance to the goal, m; |w|: body rate, rad/s):
  r = alive - w_dist min(1, d / dist_scale) - w_rates min(1, |w| / rates_scale)
      - w_action min(1, mean(a^2)) + w_progress (d_prev - d) + w_goal [d < goal_radius]
      - w_collision (new contacts with other drones)
and r = -crash at the step it terminates (crashed, out of bounds: farther than `bounds` m from its
start on an axis or below 5 cm; hit an obstacle). Each weight can be set with reward={...}.
  HoverEnv: alive 1, dist 0.8 (dist_scale 1 m), rates 0.1 (scale 2 pi), action 0.1, crash 10:
      r is in [0, 1] while flying, so every step survived adds and ending early never pays.
  ReachEnv: alive 0.5, dist 0.3 (scale 3 m), rates 0.1, action 0.1, progress 10, goal 0.5 within
      0.1 m, crash 10: the progress term sums to 10 (d_0 - d_T) (a potential: it cannot be farmed),
      the rest is >= 0 per step.
An episode is truncated after `episode_seconds`.

Start states: per drone and reset, uniform within +- start_spread of the start (position 0.15 m
each axis, velocity 0.2 m/s, attitude 0.2 rad in roll, pitch and yaw, rates 0.5 rad/s); set
start_spread={"position": ..., "velocity": ..., "attitude": ..., "rates": ...} or a number (the
factor on all four). Domain randomisation, per drone and reset: randomize={"mass": 0.1, "inertia":
0.1, "thrust_coefficient": 0.1, "torque_coefficient": 0.1, "motor_tau": 0.2, "drag": 0.5} (relative
half-widths: x (1 + u), u uniform in +-), the controller and the action scaling keep the nominal
model. Disturbances: disturbance={"wind": m/s (steady, horizontal, per reset, speed uniform in
[0, wind]), "push_probability": per step, "push_force": N, "push_duration": s}. All seeded by reset(seed).
reset(options=...) takes {"start_spread", "randomize", "disturbance"} for that reset only, and
"goal": (3,) or (N, 3).

Sensor observations: observations=("state", "lidar", ...) gives a Dict observation space, each
entry per drone (a leading axis of N for N drones) and sampled at the control rate:
  "state": the numbers above; "range": (1,) m, a downward range finder (max 8 m; a miss reads 8);
  "lidar": (8 * 90,) m, an 8-channel lidar (-15..15 deg, 90 azimuths, max 10 m; a miss reads 10);
  "imu": (6,) specific force (m/s^2) and rates (rad/s), body frame, with BMI088-like noise;
  "rgb": (48, 64, 3) uint8 and "depth": (48, 64) float32 m (inf beyond 20 m), a forward camera.
ForestEnv: reach a goal 12 m away through a random forest of 30 poles (a new forest each reset),
observing the lidar by default; touching a pole ends the episode (r = -crash).
render() returns an image with render_mode="rgb_array", None with render_mode=None.
"""

import json
import math
import os

import numpy as np

from . import _core

try:  # the Gymnasium path
    import gymnasium as _gym
    from gymnasium import spaces as _spaces

    _Env = _gym.Env
    _VectorBase = _gym.vector.VectorEnv
    Box = _spaces.Box
    Dict = _spaces.Dict
    HAVE_GYMNASIUM = True
except ImportError:  # the stand-alone path: the same API, no dependency
    HAVE_GYMNASIUM = False

    class _Env:
        """gymnasium.Env's contract, the parts a user reaches for: metadata, render_mode, spec,
        np_random (seeded by reset(seed=...)), unwrapped, close, the context manager."""
        metadata = {"render_modes": []}
        render_mode = None
        spec = None
        _np_random = None

        @property
        def np_random(self):
            if self._np_random is None:
                self._np_random = np.random.default_rng()
            return self._np_random

        @np_random.setter
        def np_random(self, value):
            self._np_random = value

        @property
        def unwrapped(self):
            return self

        def reset(self, *, seed=None, options=None):
            if seed is not None:
                self._np_random = np.random.default_rng(seed)

        def close(self):
            pass

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.close()
            return False

        def __str__(self):
            return f"<{type(self).__name__} instance>" if self.spec is None else f"<{type(self).__name__}<{self.spec.id}>>"

    class _VectorBase:
        """gymnasium.vector.VectorEnv's contract (see VectorEnv below)."""
        metadata = {}
        render_mode = None
        spec = None
        closed = False

        @property
        def unwrapped(self):
            return self

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.close()
            return False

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
            if self.dtype.kind in "ui":
                return self._rng.integers(low, high, endpoint=True).astype(self.dtype)
            return self._rng.uniform(low, high).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

        __contains__ = contains

        def __eq__(self, other):
            return isinstance(other, Box) and self.shape == other.shape and self.dtype == other.dtype and \
                np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high)

        def __repr__(self):
            return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    class Dict:
        """A dict of spaces (gymnasium.spaces.Dict, the parts used here)."""

        def __init__(self, spaces, seed=None):
            self.spaces = dict(spaces)

        def seed(self, seed=None):
            for k, sp in enumerate(self.spaces.values()):
                sp.seed(None if seed is None else seed + k)
            return [seed]

        def sample(self):
            return {k: sp.sample() for k, sp in self.spaces.items()}

        def contains(self, x):
            return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(sp.contains(x[k]) for k, sp in self.spaces.items())

        __contains__ = contains

        def __getitem__(self, k):
            return self.spaces[k]

        def keys(self):
            return self.spaces.keys()

        def __repr__(self):
            return "Dict(" + ", ".join(f"{k}: {sp!r}" for k, sp in self.spaces.items()) + ")"


ACTION_TYPES = ("rotors", "ctbr", "target", "velocity", "thrust")
ACTION_SIZES = {"rotors": 4, "ctbr": 4, "target": 3, "velocity": 3, "thrust": 1}
OBS_SIZE = 13
OBSERVATIONS = ("state", "range", "lidar", "imu", "rgb", "depth")
LIDAR_SHAPE = (8, 90)
CAMERA_SIZE = (64, 48)
SPREAD = {"position": 0.15, "velocity": 0.2, "attitude": 0.2, "rates": 0.5}
RANDOMIZE_KEYS = ("mass", "inertia", "thrust_coefficient", "torque_coefficient", "motor_tau", "drag")
DISTURBANCE_KEYS = ("wind", "push_probability", "push_force", "push_duration")


def _batched_box(space, n):
    """Gymnasium's batch_space for a Box: n copies along a new first axis."""
    if isinstance(space, Dict):
        return Dict({k: _batched_box(sp, n) for k, sp in space.spaces.items()})
    return Box(np.broadcast_to(space.low, (n,) + space.shape), np.broadcast_to(space.high, (n,) + space.shape),
               (n,) + space.shape, space.dtype)


def _sensor_yaml(kind, hz):
    """The scene's sensor entry behind an observation (its name is the observation's)."""
    return {
        "range": "{type: range, name: range, direction: [0, 0, -1], max_range: 8, rate_hz: %g}" % hz,
        "lidar": "{type: lidar, name: lidar, channels: %d, points_per_channel: %d, vertical_fov_deg: [-15, 15], max_range: 10, "
                 "rate_hz: %g}" % (LIDAR_SHAPE + (hz,)),
        "imu": "{type: imu, name: imu, rate_hz: %g, accel_noise_density: 2.0e-3, accel_random_walk: 3.0e-3, "
               "gyro_noise_density: 1.7e-4, gyro_random_walk: 2.0e-5}" % hz,
    }[kind]


def _number(name, v, lo=0.0, strict=True):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(v) or \
            not (v > lo if strict else v >= lo):
        raise ValueError(f"{name}: expected a finite {'positive ' if strict and lo == 0 else ''}number, got {v!r}")
    return float(v)


class _DroneEnv(_Env):
    """The environments' common part: the scene, the task given to the core, the API."""
    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}
    REWARD = {}
    GOAL_OFFSET = (0.0, 0.0, 0.0)
    GOAL_BOX = (0.0, 0.0, 0.0)
    DEFAULT_ACTION = "rotors"

    def __init__(self, n_drones=1, action_type=None, model="crazyflie", physics_hz=500, control_hz=50, episode_seconds=5.0,
                 bounds=2.0, altitude=1.0, render_mode=None, render_size=(320, 240), observations=("state",),
                 observe_rotors=False, action_history=0, neighbours=0, start_spread=None, randomize=None,
                 disturbance=None, reward=None, max_speed=1.0, spacing=1.0, threads=1, _num_envs=1, _autoreset="disabled"):
        action_type = self.DEFAULT_ACTION if action_type is None else action_type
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
        episode_seconds, bounds, altitude = (_number(n, v) for n, v in
                                             (("episode_seconds", episode_seconds), ("bounds", bounds), ("altitude", altitude)))
        max_speed, spacing = _number("max_speed", max_speed), _number("spacing", spacing)
        if not isinstance(model, str) or not model:
            raise ValueError(f"model: expected a model name or file as a str, got {model!r}")
        if render_mode not in (None, "rgb_array"):
            raise ValueError("render_mode: expected None or 'rgb_array'")
        for name, v in (("action_history", action_history), ("neighbours", neighbours)):
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 64:
                raise ValueError(f"{name}: expected a whole number from 0 to 64, got {v!r}")
        self.n, self.action_type, self.model_name = n_drones, action_type, model
        self.physics_hz, self.control_hz = physics_hz, control_hz
        self.ticks_per_step = physics_hz // control_hz
        self.episode_seconds, self.bounds, self.altitude = episode_seconds, bounds, altitude
        self.max_steps = max(1, int(round(episode_seconds * control_hz)))
        self.render_mode, self.render_size = render_mode, tuple(render_size)
        self.spacing = spacing
        self.start = np.array([[spacing * i, 0.0, altitude] for i in range(n_drones)]) + self._start_offset()
        self.task = {"action": action_type, "ticks_per_step": self.ticks_per_step, "max_steps": self.max_steps, "bounds": bounds,
                     "reach": bounds, "max_speed": max_speed, "observe_rotors": bool(observe_rotors),
                     "action_history": action_history, "neighbours": neighbours, "goal_offset": list(self.GOAL_OFFSET),
                     "goal_box": list(self.GOAL_BOX), "any_done": self._any_done(), "autoreset": _autoreset}
        self.task.update(self._task_options(start_spread, randomize, disturbance, reward, base=None))
        if "rgb" in observations or "depth" in observations:
            threads = 1  # the cameras draw with one GL context, on the calling thread
        self.core = _core.EnvBatch(os.path.join(_core.source_root, "scenes", "_env.yaml"), self._scene_text(), _num_envs, self.task,
                                   threads)
        self.drone_names = self.core.drone_names
        self._obs_size = self.core.observation_size  # the core's layout (engine/env_core.hpp)
        shape = lambda k: (k,) if n_drones == 1 else (n_drones, k)  # noqa: E731
        self.action_space = Box(-1.0, 1.0, shape(self.core.action_size), np.float32)
        lead = () if n_drones == 1 else (n_drones,)
        if observations == ("state",):
            self.observation_space = Box(-np.inf, np.inf, lead + (self._obs_size,), np.float32)
        else:
            w, h = CAMERA_SIZE
            spaces = {
                "state": Box(-np.inf, np.inf, lead + (self._obs_size,), np.float32),
                "range": Box(0.0, 8.0, lead + (1,), np.float32),
                "lidar": Box(0.0, 10.0, lead + (LIDAR_SHAPE[0] * LIDAR_SHAPE[1],), np.float32),
                "imu": Box(-np.inf, np.inf, lead + (6,), np.float32),
                "rgb": Box(0, 255, lead + (h, w, 3), np.uint8),
                "depth": Box(0.0, np.inf, lead + (h, w), np.float32),
            }
            self.observation_space = Dict({k: spaces[k] for k in observations})
        self._started = False
        self.goal = self.start.copy()

    # --- the scene and the task -------------------------------------------------------------
    def _start_offset(self):
        return np.zeros(3)

    def _any_done(self):
        return True

    def _task_options(self, start_spread, randomize, disturbance, reward, base):
        """The core's task keys for these options (None: the class default, or `base`'s)."""
        out = {}
        if start_spread is not None or base is None:
            spread = dict(SPREAD)
            if isinstance(start_spread, dict):
                unknown = set(start_spread) - set(SPREAD)
                if unknown:
                    raise ValueError(f"start_spread: unknown keys {sorted(unknown)} (expected {sorted(SPREAD)})")
                spread.update({k: _number(f"start_spread.{k}", v, strict=False) for k, v in start_spread.items()})
            elif start_spread is not None:
                factor = _number("start_spread", start_spread, strict=False)
                spread = {k: v * factor for k, v in SPREAD.items()}
            out.update({"start_" + k: v for k, v in spread.items()})
        if randomize is not None or base is None:
            r = dict(randomize or {})
            unknown = set(r) - set(RANDOMIZE_KEYS)
            if unknown:
                raise ValueError(f"randomize: unknown keys {sorted(unknown)} (expected {list(RANDOMIZE_KEYS)})")
            out.update({k: _number(f"randomize.{k}", r.get(k, 0.0), strict=False) for k in RANDOMIZE_KEYS})
        if disturbance is not None or base is None:
            d = dict(disturbance or {})
            unknown = set(d) - set(DISTURBANCE_KEYS)
            if unknown:
                raise ValueError(f"disturbance: unknown keys {sorted(unknown)} (expected {list(DISTURBANCE_KEYS)})")
            out.update({k: _number(f"disturbance.{k}", d.get(k, 0.1 if k == "push_duration" else 0.0), strict=False)
                        for k in DISTURBANCE_KEYS})
        if reward is not None or base is None:
            w = dict(self.REWARD)
            w.update(reward or {})
            out["reward"] = w
        return out

    def _controller(self):
        # Every loop at the physics rate (the outer position loop at half of it), so that any
        # physics_hz works with the model's gains.
        hz = self.physics_hz
        if self.action_type in ("rotors", "ctbr", "thrust"):
            kind = "ctbr" if self.action_type == "ctbr" else "rotors"
            return "{type: external, input: %s, rate_hz: %d, position_rate_hz: %d}" % (kind, hz, hz)
        return "{type: cascaded, rate_hz: %d, position_rate_hz: %g}" % (hz, hz / 2 if hz % 2 == 0 else hz)

    def _scene_text(self):
        lines = [f"name: {type(self).__name__.lower()}", f"duration: {self.episode_seconds}",
                 f"world: {{physics_hz: {self.physics_hz}, gravity: 9.81, ground: true, log_hz: {self.control_hz}}}",
                 "drones:"]
        sensors = [_sensor_yaml(k, self.control_hz) for k in self.observations if k in ("range", "lidar", "imu")]
        if "rgb" in self.observations or "depth" in self.observations:
            channels = ", ".join(k for k in ("rgb", "depth") if k in self.observations)
            sensors.append("{type: camera, name: camera, size: [%d, %d], fov_deg: 75, rate_hz: %g, position: [0.05, 0, 0], "
                           "channels: [%s], near: 0.05, far: 20}" % (CAMERA_SIZE + (self.control_hz, channels)))
        extra = f", sensors: [{', '.join(sensors)}]" if sensors else ""
        for i, p in enumerate(self.start):
            # The model as one quoted scalar (JSON's string is YAML's): never pasted into the text.
            lines.append(f"  - {{name: d{i}, model: {json.dumps(self.model_name)}, position: [{p[0]!r}, {p[1]!r}, {p[2]!r}], "
                         f"controller: {self._controller()}{extra}}}")
        return "\n".join(lines) + "\n" + self._world_text()

    def _world_text(self):
        return ""

    # --- between the core and the API -----------------------------------------------------
    def _world_obs(self, obs, m):
        """World m's observation as the space has it: the state array, or a dict with the sensors."""
        state = obs[m]
        if self.observations == ("state",):
            return state[0] if self.n == 1 else state
        readings = self.core.sensors(m)
        out = {}
        for k in self.observations:
            if k == "state":
                v = state
            else:
                per = []
                for name in self.drone_names:
                    r = readings[name]["camera" if k in ("rgb", "depth") else k]
                    per.append(np.array([r["range"]], np.float32) if k == "range" else
                               r["ranges"].reshape(-1) if k == "lidar" else
                               r["imu"].astype(np.float32) if k == "imu" else r[k])
                v = np.stack(per)
            out[k] = v[0] if self.n == 1 else v
        return out

    def _new_layout(self, m, rng):
        """A new world layout at a reset (ForestEnv moves its poles)."""

    def _info(self, m, details):
        crashed, out, hit = details["crashed"][m], details["out_of_bounds"][m], details["hit_obstacle"][m]
        return {"time": float(details["time"][m]), "distance": details["distance"][m].copy(), "crashed": bool(crashed.any()),
                "out_of_bounds": bool(out.any()), "hit_obstacle": bool(hit.any()), "active": details["active"][m].copy()}

    # --- Gymnasium API ----------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = set(options) - {"start_spread", "randomize", "disturbance", "goal"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)} (start_spread, randomize, disturbance, goal)")
        temporary = self._task_options(options.get("start_spread"), options.get("randomize"), options.get("disturbance"), None,
                                       base=self.task)
        if temporary:
            self._configure(temporary)
        self._new_layout(0, self.np_random)
        try:
            # The core's stream from the episode's rng: reset(seed=s) gives one episode, bit for bit.
            obs = self.core.reset([int(self.np_random.integers(0, 2**63))])
        finally:
            if temporary:
                self._configure({k: self.task[k] for k in temporary})
        if "goal" in options:
            goal = np.asarray(options["goal"], np.float64).reshape(-1, 3)
            self.core.set_goals(0, np.broadcast_to(goal, (self.n, 3)))
            obs = self.core.observation()
        self.goal = self.core.state(0)["goal"]
        self._started = True
        d = self.core.details()
        return self._world_obs(obs, 0), {"time": 0.0, "distance": d["distance"][0].copy()}

    def _configure(self, keys):
        """Per-reset task keys (spreads, randomisation, disturbances) for the resets from now on."""
        self.core.configure(keys)

    def step(self, action):
        if not self._started:
            raise RuntimeError("call reset() before step()")
        action = np.asarray(action, np.float32)
        if action.shape != self.action_space.shape:
            raise ValueError(f"action: expected shape {self.action_space.shape}, got {action.shape}")
        obs, reward, term, trunc, wterm, wtrunc, _ = self.core.step(action.reshape(1, self.n, -1))
        d = self.core.details()
        info = self._info(0, d)
        return self._world_obs(obs, 0), float(reward[0].mean()), bool(wterm[0]), bool(wtrunc[0]), info

    def render(self):
        if self.render_mode is None:
            return None
        return self.core.render(0, self.render_size[0], self.render_size[1])

    def close(self):
        self._started = False

    def model(self, drone=0, nominal=True):
        """Drone i's parameters: the nominal model (what the controller and the actions assume)
        or, nominal=False, the plant it flies with this episode (randomised)."""
        return self.core.plant(0, drone, nominal)


class HoverEnv(_DroneEnv):
    """Hold the start position (1 m up) from a spread start state. Reward (per step, in [0, 1]):
    1 - 0.8 min(1, d / 1 m) - 0.1 min(1, |w| / 2 pi) - 0.1 min(1, mean(a^2)); -10 at a crash."""
    REWARD = {"alive": 1.0, "dist": 0.8, "dist_scale": 1.0, "rates": 0.1, "rates_scale": 2 * math.pi, "action": 0.1,
              "progress": 0.0, "goal": 0.0, "crash": 10.0, "collision": 1.0}


class ReachEnv(_DroneEnv):
    """Fly to a goal drawn at reset within +-1 m (x, y) and +-0.5 m (z) of the start: reward
    0.5 - 0.3 min(1, d / 3 m) - 0.1 min(1, |w| / 2 pi) - 0.1 min(1, mean(a^2)) + 10 (d_prev - d)
    + 0.5 [d < 0.1 m]; -10 at a crash."""
    GOAL_BOX = (1.0, 1.0, 0.5)
    REWARD = {"alive": 0.5, "dist": 0.3, "dist_scale": 3.0, "rates": 0.1, "rates_scale": 2 * math.pi, "action": 0.1,
              "progress": 10.0, "goal": 0.5, "goal_radius": 0.1, "crash": 10.0, "collision": 1.0}


class VisionReachEnv(ReachEnv):
    """ReachEnv seen through the drone's own sensors: a forward 64 x 48 RGB + depth camera and
    the IMU (a Dict observation: "rgb", "depth", "imu", and "state" unless left out)."""

    def __init__(self, observations=("state", "rgb", "depth", "imu"), **kwargs):
        super().__init__(observations=observations, **kwargs)


class ForestEnv(ReachEnv):
    """Reach a goal 12 m ahead through a random forest of 30 poles (a new forest each reset):
    ReachEnv's reward; touching a pole ends the episode with -10. Observes the lidar by default."""
    GOAL_OFFSET = (12.0, 0.0, 0.0)
    GOAL_BOX = (0.0, 0.0, 0.0)
    DEFAULT_ACTION = "target"
    POLES = 30

    def __init__(self, observations=("state", "lidar"), episode_seconds=20.0, **kwargs):
        kwargs.setdefault("bounds", 14.0)
        super().__init__(observations=observations, episode_seconds=episode_seconds, **kwargs)

    def _start_offset(self):
        return np.array([-6.0, 0.0, 0.0])

    def _world_text(self):
        # The poles' first layout; each reset lays them out again (_new_layout).
        return ("obstacles:\n  - {name: tree, shape: cylinder, radius: 0.15, height: 4, count: %d, layout: random, "
                "box: {min: [-4, -5, 0], max: [4, 5, 0]}, spacing: 1.2, seed: 1}\n" % self.POLES)

    def _new_layout(self, m, rng):
        # Poles between the start and the goal, 1.2 m apart (drawn until they fit), from the episode's rng.
        placed = []
        while len(placed) < self.POLES:
            p = rng.uniform([-4.0, -5.0], [4.0, 5.0])
            if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 >= 1.2 ** 2 for q in placed):
                placed.append(p)
        for k, (x, y) in enumerate(placed):
            self.core.move_obstacle(m, k, [float(x), float(y), 2.0])


class VectorEnv(_VectorBase):
    """num_envs copies of `env_class(**kwargs)`, each its own world, stepped in one C++ call over
    `threads` threads (default: every core), with Gymnasium 1.x's vector semantics:

    - observation_space / action_space batched (a leading num_envs axis), single_* for one env;
    - autoreset_mode "next_step" (Gymnasium's default): the step after an episode ends resets that
      env and returns its first observation, reward 0, terminated and truncated False (the action
      is not used); "same_step": it resets at once, the last observation of the ended episode in
      infos["final_obs"] and its infos in infos["final_info"] (masks "_final_obs", "_final_info");
      "disabled": call reset(options={"reset_mask": mask}) yourself;
    - infos as a dict of arrays, each key `k` with its mask `_k`: "time", "distance" (mean over the
      env's drones), "crashed", "out_of_bounds", "hit_obstacle", and "episode" {"r", "l", "t"}
      (return, length, time) with "_episode" where an episode ended at this step;
    - call(name, ...), get_attr(name), set_attr(name, values) on the envs (per-env state: "goal",
      "model"; else the shared template's attribute); close(); render() (a tuple of images).
    Bit-identical whatever `threads` is (each world its own stream; tested).
    """

    AUTORESET_MODES = ("next_step", "same_step", "disabled")

    def __init__(self, env_class, num_envs, autoreset_mode="next_step", threads=None, **kwargs):
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) or not 1 <= num_envs <= 100000:
            raise ValueError("num_envs: expected a whole number from 1 to 100000 (and at most 100,000 drones in all)")
        mode = getattr(autoreset_mode, "name", autoreset_mode)
        mode = mode.lower() if isinstance(mode, str) else mode
        if mode not in self.AUTORESET_MODES:
            raise ValueError(f"autoreset_mode: expected one of {self.AUTORESET_MODES}, got {autoreset_mode!r}")
        if threads is None:
            threads = min(num_envs, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
        self.env = env_class(_num_envs=num_envs, _autoreset=mode, threads=threads, **kwargs)
        self.core = self.env.core
        self.num_envs = num_envs
        self.autoreset_mode = mode
        self.single_action_space = self.env.action_space
        self.single_observation_space = self.env.observation_space
        self.action_space = _batched_box(self.single_action_space, num_envs)
        self.observation_space = _batched_box(self.single_observation_space, num_envs)
        self.render_mode = self.env.render_mode
        self.metadata = dict(self.env.metadata, autoreset_mode=self._gym_mode(mode))
        self.closed = False
        self._started = False
        self._np_random = None

    @staticmethod
    def _gym_mode(mode):
        if HAVE_GYMNASIUM:
            try:
                from gymnasium.vector import AutoresetMode
                return AutoresetMode(mode)
            except ImportError:  # gymnasium before 1.1
                pass
        return mode

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @property
    def num_drones(self):
        return self.env.n

    def _obs(self, obs):
        if self.env.observations == ("state",):
            return obs[:, 0] if self.env.n == 1 else obs
        per = [self.env._world_obs(obs, m) for m in range(self.num_envs)]
        return {k: np.stack([p[k] for p in per]) for k in self.env.observations}

    def reset(self, *, seed=None, options=None):
        """seed: an int (env i gets seed + i), a list of num_envs ints or None, or None.
        options: as the single env's ({"start_spread", "randomize", "disturbance", "goal"}), and
        "reset_mask" (num_envs bools): only those envs."""
        if self.closed:
            raise RuntimeError("the environment was closed")
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if isinstance(seed, (list, tuple)):
            if len(seed) != self.num_envs:
                raise ValueError(f"seed: expected {self.num_envs} seeds, got {len(seed)}")
            seeds = list(seed)
        elif seed is None:
            seeds = [None] * self.num_envs
        else:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise ValueError("seed: expected a whole number >= 0")
            seeds = [int(seed) + i for i in range(self.num_envs)]
            self._np_random = np.random.default_rng(int(seed))
        # Each env's draws from its own seed, in the order env_class(...).reset(seed=s) makes them
        # (its layout, then the core's stream), or from the vector's rng when no seed is given.
        rngs = [np.random.default_rng(s) if s is not None else self.np_random for s in seeds]
        unknown = set(options) - {"start_spread", "randomize", "disturbance", "goal"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)} (start_spread, randomize, disturbance, goal, reset_mask)")
        temporary = self.env._task_options(options.get("start_spread"), options.get("randomize"), options.get("disturbance"), None,
                                           base=self.env.task)
        if temporary:
            self.env._configure(temporary)
        try:
            streams = []
            for m in range(self.num_envs):
                if mask is None or mask[m]:
                    self.env._new_layout(m, rngs[m])
                streams.append(int(rngs[m].integers(0, 2**63)))
            obs = self.core.reset(streams, None if mask is None else np.asarray(mask, bool))
        finally:
            if temporary:
                self.env._configure({k: self.env.task[k] for k in temporary})
        if "goal" in options:
            goal = np.broadcast_to(np.asarray(options["goal"], np.float64).reshape(-1, 3), (self.env.n, 3))
            for m in range(self.num_envs):
                if mask is None or mask[m]:
                    self.core.set_goals(m, goal)
            obs = self.core.observation()
        self._started = True
        d = self.core.details()
        everywhere = np.ones(self.num_envs, bool)
        return self._obs(obs), {"time": d["time"].copy(), "_time": everywhere, "distance": d["distance"].mean(axis=1),
                                "_distance": everywhere}

    def step(self, actions):
        if self.closed:
            raise RuntimeError("the environment was closed")
        if not self._started:
            raise RuntimeError("step: call reset() first")
        actions = np.asarray(actions, np.float32)
        if actions.shape != self.action_space.shape:
            raise ValueError(f"actions: expected shape {self.action_space.shape}, got {actions.shape}")
        obs, reward, term, trunc, wterm, wtrunc, _ = self.core.step(actions.reshape(self.num_envs, self.env.n, -1))
        d = self.core.details()
        ended = wterm | wtrunc
        if ended.any() and self.autoreset_mode == "next_step":
            # The next step resets these worlds: their next layout now (ForestEnv's poles).
            for m in np.flatnonzero(ended):
                self.env._new_layout(int(m), self.np_random)
        everywhere = np.ones(self.num_envs, bool)
        infos = {"time": d["time"].copy(), "_time": everywhere, "distance": d["distance"].mean(axis=1), "_distance": everywhere,
                 "crashed": d["crashed"].any(axis=1), "_crashed": everywhere,
                 "out_of_bounds": d["out_of_bounds"].any(axis=1), "_out_of_bounds": everywhere,
                 "hit_obstacle": d["hit_obstacle"].any(axis=1), "_hit_obstacle": everywhere}
        if ended.any():
            dt = 1.0 / self.env.control_hz
            infos["episode"] = {"r": np.where(ended, d["episode_return"], 0.0), "l": np.where(ended, d["steps"], 0),
                                "t": np.where(ended, d["steps"] * dt, 0.0),
                                "_r": ended, "_l": ended, "_t": ended}
            infos["_episode"] = ended
            if self.autoreset_mode == "same_step":
                infos["final_obs"] = self._obs(d["final_obs"])
                infos["_final_obs"] = ended
                infos["final_info"] = {k: v for k, v in infos.items() if not k.startswith("final")}
                infos["_final_info"] = ended
        rewards = reward.mean(axis=1)  # 0 where the step reset the world
        return self._obs(obs), rewards, wterm.copy(), wtrunc.copy(), infos

    def call(self, name, *args, **kwargs):
        """name(*args, **kwargs) on each env: a tuple of num_envs results ("render", "model",
        "state"; an attribute that is not callable is returned as it is)."""
        if name == "render":
            return self.render()
        if name == "model":
            return tuple(self.core.plant(m, kwargs.get("drone", args[0] if args else 0), kwargs.get("nominal", False))
                         for m in range(self.num_envs))
        if name == "state":
            return tuple(self.core.state(m) for m in range(self.num_envs))
        value = getattr(self.env, name)
        return tuple(value(*args, **kwargs) if callable(value) else value for _ in range(self.num_envs))

    def get_attr(self, name):
        """Each env's attribute: "goal" (N, 3) per env, else the template's (the same for all)."""
        if name == "goal":
            return tuple(self.core.state(m)["goal"] for m in range(self.num_envs))
        return tuple(getattr(self.env, name) for _ in range(self.num_envs))

    def set_attr(self, name, values):
        """Sets an attribute on every env: "goal" (one (N, 3) per env, or one for all), else the
        shared template's (a value or num_envs equal values)."""
        if not isinstance(values, (list, tuple)):
            values = [values] * self.num_envs
        if len(values) != self.num_envs:
            raise ValueError(f"set_attr: expected {self.num_envs} values, got {len(values)}")
        if name == "goal":
            for m, g in enumerate(values):
                self.core.set_goals(m, np.broadcast_to(np.asarray(g, np.float64).reshape(-1, 3), (self.env.n, 3)))
            return
        first = values[0]
        if any(not np.array_equal(np.asarray(v), np.asarray(first)) for v in values):
            raise ValueError(f"set_attr: '{name}' is shared by the envs; give one value")
        setattr(self.env, name, first)

    def render(self):
        if self.render_mode is None:
            return None
        w, h = self.env.render_size
        return tuple(self.core.render(m, w, h) for m in range(self.num_envs))

    def close(self, **kwargs):
        self.closed = True
        self._started = False

    def __repr__(self):
        return f"VectorEnv({type(self.env).__name__}, num_envs={self.num_envs}, autoreset_mode={self.autoreset_mode!r})"


class ParallelEnv:
    """N drones in one world as N agents, with PettingZoo's parallel API (without depending on it):
    possible_agents / agents (drone names), observation_space(agent), action_space(agent),
    reset(seed, options) -> (observations, infos), step(actions) -> (observations, rewards,
    terminations, truncations, infos), each a dict by agent. Each drone has its own reward and
    termination: a crashed (or out of bounds) drone gets -crash once and leaves `agents`, the rest
    fly on; the episode ends when none is left or at the time limit. Observations include the
    `neighbours` nearest drones (default 3) and contacts between drones cost `collision` each.

        par = dronesim.envs.ParallelEnv(dronesim.envs.HoverEnv, n_drones=4)
    """
    metadata = {"name": "dronesim_parallel_v0", "render_modes": ["rgb_array"]}

    def __init__(self, env_class=HoverEnv, n_drones=4, neighbours=3, **kwargs):
        cls = type(f"Parallel{env_class.__name__}", (env_class,), {"_any_done": lambda self: False})
        self.env = cls(n_drones=n_drones, neighbours=neighbours, **kwargs)
        self.possible_agents = list(self.env.drone_names)
        self.agents = []
        single = lambda sp: Box(sp.low[0], sp.high[0], sp.shape[1:], sp.dtype) if n_drones > 1 else sp  # noqa: E731
        self._obs_space = single(self.env.observation_space) if isinstance(self.env.observation_space, Box) else None
        self._act_space = single(self.env.action_space)
        self.render_mode = self.env.render_mode

    def observation_space(self, agent):
        return self._obs_space

    def action_space(self, agent):
        return self._act_space

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def _split(self, obs):
        o = obs if self.env.n > 1 else obs[None]
        return {a: o[i] for i, a in enumerate(self.possible_agents) if a in self.agents}

    def reset(self, seed=None, options=None):
        obs, _ = self.env.reset(seed=seed, options=options)
        self.agents = list(self.possible_agents)
        return self._split(obs), {a: {} for a in self.agents}

    def step(self, actions):
        k = self._act_space.shape[0]
        a = np.zeros((self.env.n, k), np.float32)
        for i, name in enumerate(self.possible_agents):
            if name in actions:
                a[i] = actions[name]
        obs, reward, term, trunc, wterm, wtrunc, _ = self.env.core.step(a.reshape(1, self.env.n, k))
        d = self.env.core.details()
        o = obs[0]
        live = {n: self.possible_agents.index(n) for n in self.agents}  # name -> drone index
        out_obs = {n: o[i] for n, i in live.items()}
        rewards = {n: float(reward[0, i]) for n, i in live.items()}
        terms = {n: bool(term[0, i]) for n, i in live.items()}
        truncs = {n: bool(trunc[0, i]) or bool(wtrunc[0]) for n, i in live.items()}
        infos = {n: {"distance": float(d["distance"][0, i]), "crashed": bool(d["crashed"][0, i])} for n, i in live.items()}
        self.agents = [n for n in live if not (terms[n] or truncs[n])]
        return out_obs, rewards, terms, truncs, infos

    def render(self):
        return self.env.render()

    def state(self):
        """The whole world's observation (N, D)."""
        return self.env.core.observation()[0]

    def close(self):
        self.env.close()


# --- registration --------------------------------------------------------------------------

class EnvSpec:
    """gymnasium.envs.registration.EnvSpec's fields, for the stand-alone path."""

    def __init__(self, id, entry_point, kwargs=None):
        self.id, self.entry_point, self.kwargs = id, entry_point, dict(kwargs or {})
        self.max_episode_steps = None  # the environments truncate themselves (episode_seconds)

    def __repr__(self):
        return f"EnvSpec(id={self.id!r}, entry_point={self.entry_point!r})"


IDS = {"dronesim/Hover-v0": HoverEnv, "dronesim/Reach-v0": ReachEnv, "dronesim/Forest-v0": ForestEnv,
       "dronesim/VisionReach-v0": VisionReachEnv}
registry = {}


def _vector_entry(env_class):
    def make_vector(num_envs=1, **kwargs):
        return VectorEnv(env_class, num_envs, **kwargs)
    return make_vector


def register():
    """Registers dronesim/Hover-v0, Reach-v0, Forest-v0 and VisionReach-v0: with gymnasium (when it
    is installed: gymnasium.make("dronesim/Hover-v0"), gymnasium.make_vec(..., vectorization_mode=
    "vector_entry_point") gives the batched VectorEnv), and always with dronesim.envs.make / make_vec."""
    for env_id, cls in IDS.items():
        registry[env_id] = EnvSpec(env_id, f"dronesim.envs:{cls.__name__}")
        if HAVE_GYMNASIUM and env_id not in _gym.envs.registry:
            _gym.register(id=env_id, entry_point=f"dronesim.envs:{cls.__name__}", vector_entry_point=_vector_entry(cls),
                          disable_env_checker=False)


def make(env_id, **kwargs):
    """The environment registered as env_id (stand-alone gymnasium.make), its spec set."""
    if env_id not in registry:
        raise ValueError(f"no environment '{env_id}' (registered: {sorted(registry)})")
    env = IDS[env_id](**kwargs)
    env.spec = EnvSpec(env_id, registry[env_id].entry_point, kwargs)
    return env


def make_vec(env_id, num_envs=1, **kwargs):
    """The batched VectorEnv of env_id (gymnasium.make_vec with the vector entry point)."""
    if env_id not in registry:
        raise ValueError(f"no environment '{env_id}' (registered: {sorted(registry)})")
    vec = VectorEnv(IDS[env_id], num_envs, **kwargs)
    vec.spec = EnvSpec(env_id, registry[env_id].entry_point, kwargs)
    return vec


register()
