"""The Python module: parity with `dronesim run`, state and commands, errors, rendering, and the
Gymnasium-convention environments (stand-alone here; against gymnasium where it is installed)."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dronesim
from dronesim import envs

ROOT = Path(__file__).resolve().parents[2]
BIN = os.environ.get("DRONESIM_BIN", str(ROOT / "build" / "dronesim"))
SCENES = ROOT / "scenes"

EXTERNAL = """name: ext
duration: 3
world: {physics_hz: 500, gravity: 9.81, ground: true, log_hz: 50}
drones:
  - {name: a, model: crazyflie, position: [0, 0, 1], controller: {type: external, input: INPUT, rate_hz: 500}}
"""


def external(input_kind):
    return dronesim.Simulation(str(SCENES / "x.yaml"), text=EXTERNAL.replace("INPUT", input_kind))


def test_stepping_from_python_writes_the_telemetry_of_dronesim_run(tmp_path):
    scene = SCENES / "gust_rejection.yaml"
    r = subprocess.run([BIN, "run", str(scene), "--out", str(tmp_path / "cli"), "--seed", "3", "--duration", "3"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    sim = dronesim.Simulation(scene, seed=3, out_dir=tmp_path / "py")
    sim.step(700)
    sim.run_until(3.0)
    assert sim.ticks == 3000 and sim.time == pytest.approx(3.0)
    summary = sim.close()
    cli = (tmp_path / "cli" / "telemetry.csv").read_bytes()
    assert len(cli) > 10000
    assert (tmp_path / "py" / "telemetry.csv").read_bytes() == cli
    ref = json.loads((tmp_path / "cli" / "summary.json").read_text())
    for key in ("final_error_m", "rms_error_m", "max_error_m", "overshoot_pct"):
        assert summary["drones"][0][key] == ref["drones"][0][key]
    # The same run, the same plots, byte for byte.
    assert (tmp_path / "py" / "plots.png").read_bytes() == (tmp_path / "cli" / "plots.png").read_bytes()


def test_plot_draws_the_run_so_far(tmp_path):
    sim = dronesim.Simulation(SCENES / "pid_step.yaml")
    sim.run_until(2.0)
    sim.plot(tmp_path / "a.png")
    first = (tmp_path / "a.png").read_bytes()
    assert first[:8] == b"\x89PNG\r\n\x1a\n" and len(first) > 10000
    sim.run_until(4.0)
    sim.plot(tmp_path / "b.png")
    assert (tmp_path / "b.png").read_bytes() != first  # longer run, other curves
    with pytest.raises(RuntimeError, match="plot: "):
        sim.plot(tmp_path / "no" / "such" / "c.png")


# scenes/default.yaml without its scripted events: two drones hovering at their starts.
QUIET = {"events": []}


def test_state_arrays_have_the_documented_shapes_frames_and_units():
    sim = dronesim.Simulation(SCENES / "default.yaml", overrides=QUIET)
    n = len(sim.drone_names)
    assert n == sim.size >= 2
    s = sim.state()
    for key, cols in (("position", 3), ("velocity", 3), ("quaternion", 4), ("body_rates", 3), ("rotor_speeds", 4),
                      ("target", 3)):
        assert s[key].shape == (n, cols) and s[key].dtype == np.float64, key
    assert s["crashed"].shape == (n,) and s["crashed"].dtype == bool
    np.testing.assert_allclose(np.linalg.norm(s["quaternion"], axis=1), 1.0, atol=1e-12)
    # Hovering after 2 s: near the targets, level (w ~ 1), rotor speeds near the model's hover speed.
    sim.run_until(2.0)
    s = sim.state()
    assert np.all(np.linalg.norm(s["position"] - s["target"], axis=1) < 0.05)
    assert np.all(s["quaternion"][:, 0] > 0.999)
    hover = sim.model(0)["hover_speed"]
    assert abs(s["rotor_speeds"][0].mean() - hover) / hover < 0.05


def test_targets_overrides_gains_and_pushes_change_the_flight():
    sim = dronesim.Simulation(SCENES / "default.yaml", seed=1, overrides={**QUIET, "world.wind.velocity": [0, 0, 0]})
    sim.run_until(1.0)
    goal = sim.state()["position"] + [1.0, 0.0, 0.5]
    sim.set_targets(goal)
    sim.run_until(6.0)
    s = sim.state()
    np.testing.assert_allclose(s["target"], goal)
    assert np.all(np.linalg.norm(s["position"] - goal, axis=1) < 0.03)
    # A push moves the drone; then it comes back.
    name = sim.drone_names[0]
    sim.push(name, [0, 8, 0], 0.2)
    sim.run_until(6.4)
    assert abs(sim.state()["position"][0, 1] - goal[0, 1]) > 0.05
    # Softer gains: the same step is slower.
    def rise(gains):
        t = dronesim.Simulation(SCENES / "pid_step.yaml")
        if gains:
            t.set_gains("d0", **gains)
        t.run_until(1.6)
        return t.state()["position"][0, 2]
    assert rise({"kp": [3, 3, 3]}) < rise(None) - 0.1
    # An override is applied before loading, as sweep --set is.
    o = dronesim.Simulation(SCENES / "pid_step.yaml", overrides={"drones[d0].position": [2, 0, 0]})
    assert o.state()["position"][0, 0] == 2.0


def test_trajectory_from_python_is_flown():
    sim = dronesim.Simulation(SCENES / "default.yaml", overrides=QUIET)
    sim.run_until(1.0)
    p0 = sim.state()["position"][0].copy()
    sim.set_trajectory(0, {"type": "line", "to": (p0 + [1, 0, 0]).tolist(), "duration": 2.0})  # world frame
    sim.run_until(4.0)
    np.testing.assert_allclose(sim.state()["position"][0], p0 + [1, 0, 0], atol=0.03)


def test_external_rotor_wrench_and_ctbr_commands():
    sim = external("rotors")
    hover = sim.model(0)["hover_speed"]
    sim.set_rotor_commands([[hover * 1.1] * 4])
    sim.run_until(0.5)
    s = sim.state()
    assert s["velocity"][0, 2] > 0.3  # more than hover speed: it climbs
    np.testing.assert_allclose(s["rotor_speeds"][0], hover * 1.1, rtol=1e-3)  # the motors settled on the command
    # Wrench: thrust m g and no torque holds it; more thrust climbs at (T - m g) / m.
    sim = external("wrench")
    m = sim.model(0)["mass"]
    sim.set_wrench([[m * 9.81 * 1.2, 0, 0, 0]])
    sim.run_until(1.0)
    assert sim.state()["velocity"][0, 2] == pytest.approx(0.2 * 9.81 * (1.0 - 0.072), rel=0.15)  # minus the motor lag's start
    # CTBR: a commanded roll rate is reached by the body-rate loop.
    sim = external("ctbr")
    sim.set_ctbr([[m * 9.81, 1.0, 0, 0]])
    sim.run_until(0.3)
    assert sim.state()["body_rates"][0, 0] == pytest.approx(1.0, abs=0.1)
    # Commands for the wrong kind of drone are refused.
    with pytest.raises(ValueError, match="does not take rotors commands"):
        sim.set_rotor_commands([[hover] * 4])
    with pytest.raises(ValueError, match="does not take"):
        dronesim.Simulation(SCENES / "default.yaml").set_wrench(np.zeros((2, 4)))


def test_bad_input_raises_with_the_facts_of_the_command_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\ndrones:\n  - {name: a, model: crazyflie, positon: [0, 0, 1]}\n")
    with pytest.raises(dronesim.SceneError) as e:
        dronesim.Simulation(bad)
    err = e.value
    assert (err.file, err.line, err.column, err.field) == (str(bad), 3, 33, "drones[0].positon")
    assert "did you mean 'position'" in err.message
    r = subprocess.run([BIN, "run", str(bad)], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.strip() == str(err)  # the same line as the command line's
    with pytest.raises(dronesim.SceneError) as e:
        dronesim.Simulation(SCENES / "default.yaml", overrides={"world.wnd": [1, 0, 0]})
    assert "did you mean 'wind'" in e.value.message
    with pytest.raises(dronesim.SceneError):
        dronesim.Simulation(SCENES / "default.yaml", overrides={"drones[nobody].position": [0, 0, 1]})
    with pytest.raises(dronesim.SceneError):
        dronesim.Simulation(tmp_path / "missing.yaml")
    sim = dronesim.Simulation(SCENES / "default.yaml")
    n = sim.size
    for bad_targets, says in ((np.zeros((n, 2)), "expected shape"), (np.zeros(3), "expected shape"),
                              (np.full((n, 3), np.nan), "finite"), ("abc", "expected")):
        with pytest.raises(ValueError, match=says):
            sim.set_targets(bad_targets)
    with pytest.raises(ValueError, match="no drone named"):
        sim.push("nobody", [1, 0, 0], 0.1)
    with pytest.raises(ValueError, match="duration"):
        sim.push(0, [1, 0, 0], -1)
    with pytest.raises(ValueError, match="must not be negative"):
        sim.set_gains(0, kp=[-1, 1, 1])
    with pytest.raises(ValueError, match="unknown gain"):
        sim.set_gains(0, kq=[1, 1, 1])
    with pytest.raises(ValueError, match="seed"):
        dronesim.Simulation(SCENES / "default.yaml", seed=-1)
    with pytest.raises(ValueError):
        sim.step(-1)
    with pytest.warns(UserWarning, match="scripted GUI input"):
        dronesim.Simulation(ROOT / "tests" / "scenes" / "render_panel.yaml")
    sim.step(10)  # and it still runs
    assert sim.ticks == 10


def test_state_of_a_hand_built_case_in_the_documented_frames_and_units():
    # Rolled 0.3 rad about x at (1, 2, 3); no thrust (external wrench 0): free fall, dv_z = -g t.
    text = """name: hand
duration: 1
world: {physics_hz: 1000, gravity: 9.81, ground: false}
drones:
  - {name: a, model: crazyflie, position: [1, 2, 3], rpy: [0.3, 0, 0], controller: {type: external, input: wrench}}
"""
    sim = dronesim.Simulation(SCENES / "hand.yaml", text=text)
    s = sim.state()
    np.testing.assert_array_equal(s["position"], [[1, 2, 3]])
    np.testing.assert_allclose(s["quaternion"], [[math.cos(0.15), math.sin(0.15), 0, 0]], atol=1e-12)
    sim.set_wrench([[0, 0, 0, 0]])
    sim.run_until(0.5)
    s = sim.state()
    # The rotors spin down with the motor lag tau, so the thrust (w^2) decays with tau / 2: the
    # fall is g (t - tau / 2) after t (drag is small at these speeds).
    tau = sim.model(0)["motor_tau"]
    assert s["velocity"][0, 2] == pytest.approx(-9.81 * (0.5 - tau / 2), rel=0.01)
    assert abs(s["velocity"][0, 0]) < 1e-6
    # A body rate command about body x shows in body_rates[:, 0] (body frame), not in world axes.
    sim = dronesim.Simulation(SCENES / "hand.yaml", text=text.replace("input: wrench", "input: ctbr"))
    m = sim.model(0)["mass"]
    sim.set_ctbr([[m * 9.81, 0, 0.8, 0]])  # pitch rate about body y of the rolled body
    sim.run_until(0.6)  # the P rate loop with the 72 ms motor lag overshoots a little first
    w = sim.state()["body_rates"][0]
    assert w[1] == pytest.approx(0.8, abs=0.08) and abs(w[0]) < 0.05 and abs(w[2]) < 0.05


def test_render_returns_an_image_of_the_world():
    sim = dronesim.Simulation(SCENES / "default.yaml")
    sim.run_until(0.5)
    img = sim.render(size=(160, 120))
    assert img.shape == (120, 160, 3) and img.dtype == np.uint8
    assert img.std() > 5  # not blank
    near = sim.render(size=(160, 120), camera={"follow": 0, "distance": 0.6})
    assert near.shape == img.shape and not np.array_equal(near, img)
    with pytest.raises(ValueError, match="unknown camera key"):
        sim.render(size=(160, 120), camera={"zoom": 2})


def run_episode(env, seed, steps, action):
    obs, info = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(action)
        out.append(obs)
        if terminated or truncated:
            break
    return np.array(out), reward, terminated, truncated, info


@pytest.mark.parametrize("action_type", envs.ACTION_TYPES)
def test_hover_env_follows_the_gymnasium_conventions(action_type):
    env = envs.HoverEnv(action_type=action_type)
    obs, info = env.reset(seed=7)
    assert obs.shape == env.observation_space.shape == (13,) and obs.dtype == np.float32
    assert env.observation_space.contains(obs)
    assert env.action_space.shape == (envs.ACTION_SIZES[action_type],) == ({"target": 3, "velocity": 3, "thrust": 1}.get(action_type, 4),)
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    zero = np.zeros(env.action_space.shape, np.float32)
    obs, reward, terminated, truncated, info = env.step(zero)
    assert isinstance(reward, float) and not terminated and not truncated and info["time"] == pytest.approx(0.02)
    # Same seed, same episode, bit for bit; another seed, another start.
    a = run_episode(env, 3, 20, zero)[0]
    b = run_episode(env, 3, 20, zero)[0]
    c = run_episode(env, 4, 20, zero)[0]
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    with pytest.raises(ValueError, match="expected shape"):
        env.step(np.zeros(7))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.full(env.action_space.shape, np.nan))
    env.close()


def test_hover_episodes_end_by_crash_or_time_limit():
    env = envs.HoverEnv(action_type="rotors", episode_seconds=3.0)
    # All rotors at 95 % of hover (90 % of its thrust): it sinks to the ground; the episode ends with -10.
    traj, reward, terminated, truncated, info = run_episode(env, 0, 500, -np.ones(4, np.float32))
    assert terminated and not truncated and reward == -10.0 and (info["out_of_bounds"] or info["crashed"])
    # The model's own controller holding the goal: a full episode, truncated at 1 s.
    env = envs.HoverEnv(action_type="target", episode_seconds=1.0)
    traj, reward, terminated, truncated, info = run_episode(env, 0, 500, np.zeros(3, np.float32))
    assert truncated and not terminated and len(traj) == 51 and reward > -0.1


def pd_ctbr(obs, mass, kp=4.0, kd=3.0, k_att=8.0):
    """A hand-written PD hover policy for action_type="ctbr": desired acceleration from the
    position error, its direction as the desired body z, a body-rate command toward it."""
    e, v, q, w = obs[:3], obs[3:6], obs[6:10], obs[10:13]
    qw, qx, qy, qz = q
    R = np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                  [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                  [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]])
    a = -kp * e - kd * v + [0, 0, 9.81]
    thrust = mass * a @ R[:, 2]
    rates = R.T @ (k_att * np.cross(R[:, 2], a / np.linalg.norm(a)))
    rates[2] = -2.0 * math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))  # hold yaw 0
    return np.concatenate([[thrust / (mass * 9.81) - 1.0], rates / math.pi]) / [0.5, 1, 1, 1]


def test_a_pd_policy_holds_hover_within_5_cm_for_10_s_and_a_random_one_crashes():
    # A start within 2 cm of the goal, at rest.
    env = envs.HoverEnv(action_type="ctbr", episode_seconds=10.0, start_spread={"position": 0.02, "velocity": 0, "attitude": 0,
                                                                                "rates": 0})
    obs, info = env.reset(seed=2)
    mass = env.model(0)["mass"]
    worst, steps = 0.0, 0
    while True:
        obs, r, terminated, truncated, info = env.step(pd_ctbr(obs, mass).astype(np.float32))
        worst = max(worst, float(info["distance"][0]))
        steps += 1
        if terminated or truncated:
            break
    assert truncated and not terminated and steps == 500 and worst < 0.05
    env = envs.HoverEnv(action_type="rotors", episode_seconds=10.0)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(500):
        *_, terminated, truncated, info = env.step(rng.uniform(-1, 1, 4).astype(np.float32))
        if terminated or truncated:
            break
    assert terminated and not truncated and info["crashed"]  # it flips and hits the ground


def test_memory_does_not_grow_over_10000_resets():
    def rss_kib():
        with open("/proc/self/status") as f:
            return next(int(line.split()[1]) for line in f if line.startswith("VmRSS:"))
    env = envs.HoverEnv(action_type="rotors", episode_seconds=1.0)
    zero = np.zeros(4, np.float32)
    for i in range(10000):
        env.reset(seed=i)
        env.step(zero)
        if i == 999:
            at_1000 = rss_kib()
    grown = rss_kib() - at_1000
    assert grown < 4096, f"RSS grew {grown} KiB from reset 1000 to 10000"


def test_reach_env_rewards_progress_toward_a_seeded_goal():
    env = envs.ReachEnv(action_type="target", episode_seconds=4.0)
    obs, _ = env.reset(seed=11)
    goal_offset = -obs[:3]  # obs starts with position - goal
    assert 0.05 < np.linalg.norm(goal_offset) < 1.6
    total = 0.0
    for _ in range(200):
        obs, r, te, tr, info = env.step(np.zeros(3, np.float32))  # target = the goal itself
        total += r
        if te or tr:
            break
    assert tr and info["distance"][0] < 0.05 and total > 10 * np.linalg.norm(goal_offset)


def test_several_drones_in_one_world_and_vectorised_worlds():
    env = envs.HoverEnv(n_drones=3, action_type="ctbr")
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3, 13) and env.action_space.shape == (3, 4)
    obs, *_ = env.step(np.zeros((3, 4), np.float32))
    assert obs.shape == (3, 13)
    vec = envs.VectorEnv(envs.HoverEnv, 4, action_type="rotors")
    obs, _ = vec.reset(seed=5)
    assert obs.shape == (4, 13)
    actions = np.zeros((4, 4), np.float32)
    for _ in range(5):
        vobs, rewards, terms, truncs, infos = vec.step(actions)
    # The same as four environments stepped one by one.
    for i in range(4):
        single = envs.HoverEnv(action_type="rotors")
        single.reset(seed=5 + i)
        for _ in range(5):
            o, r, *_ = single.step(actions[i])
        assert np.array_equal(o, vobs[i]) and r == rewards[i]
    with pytest.raises(ValueError, match="expected shape"):
        vec.step(np.zeros((3, 4)))


def test_spaces_without_gymnasium_behave_like_gymnasiums():
    box = envs.Box(-1.0, 1.0, (4,), np.float32)
    box.seed(0)
    x = box.sample()
    assert x.shape == (4,) and x.dtype == np.float32 and box.contains(x) and not box.contains(x + 3)


def test_gymnasium_check_env_passes_where_gymnasium_is_installed():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env
    assert envs.HAVE_GYMNASIUM and isinstance(envs.HoverEnv(), gym.Env)
    for cls in (envs.HoverEnv, envs.ReachEnv):
        for action_type in envs.ACTION_TYPES:
            check_env(cls(action_type=action_type), skip_render_check=True)


@pytest.mark.parametrize("example", ["fly_and_plot.py", "hover_env.py"])
def test_the_readme_examples_run(example, tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / example)], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert ("z = 1.0" in r.stdout) if example == "fly_and_plot.py" else ("return" in r.stdout)


def test_the_readme_api_tour_runs():
    # The first Python block of README's "Python" section, as written there, from the repository root.
    text = (ROOT / "README.md").read_text()
    start = text.index("```python\nimport dronesim, numpy as np\nsim = dronesim.Simulation(\"scenes/default.yaml\"")
    block = text[start + len("```python\n"):text.index("```", start + 10)]
    r = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr


def test_hostile_python_input_is_refused_with_the_field_named():
    # The model is one scalar of the scene, never pasted text: an injection is an unknown model.
    with pytest.raises(dronesim.SceneError):
        envs.HoverEnv(model="crazyflie, position: [5,5,1]}\n  - {name: evil, model: crazyflie").reset(seed=0)
    for kwargs, field in (({"bounds": float("nan")}, "bounds"), ({"bounds": float("inf")}, "bounds"),
                          ({"episode_seconds": -1.0}, "episode_seconds"), ({"control_hz": 0}, "control_hz"),
                          ({"physics_hz": "500"}, "physics_hz"), ({"physics_hz": 500.0}, "physics_hz"),
                          ({"model": 3}, "model")):
        with pytest.raises(ValueError, match=field):
            envs.HoverEnv(**kwargs)
    with pytest.raises(ValueError, match="seed"):
        dronesim.Simulation(SCENES / "default.yaml", seed=2**64)
    with pytest.raises(ValueError, match="text: larger than the 16 MiB limit"):
        dronesim.Simulation(SCENES / "x.yaml", text="#" * (17 << 20))
    vec = envs.VectorEnv(envs.HoverEnv, 2)
    with pytest.raises(RuntimeError, match="reset"):
        vec.step(np.zeros((2, 4)))


def test_a_closed_simulation_refuses_every_command():
    sim = dronesim.Simulation(SCENES / "default.yaml", overrides=QUIET)
    sim.step(10)
    sim.close()
    for call in (lambda: sim.step(1), lambda: sim.state(), lambda: sim.set_targets(np.zeros((2, 3))),
                 lambda: sim.push(0, [1, 0, 0], 0.1), lambda: sim.render((32, 32)), lambda: sim.sensors(),
                 lambda: sim.observe(np.zeros((2, 3)), np.zeros((2, 3)), 1.0, 0.05), lambda: sim.set_target(0, [0, 0, 1]),
                 lambda: sim.plot("/tmp/x.png")):
        with pytest.raises(RuntimeError, match="closed"):
            call()
    assert sim.close()["scene"] == "default"  # closing again gives the summary again


def test_python_runs_keep_the_run_budget():
    sim = dronesim.Simulation(SCENES / "default.yaml", overrides=QUIET)
    for call in (lambda: sim.step(10**12), lambda: sim.run_until(1e12), lambda: sim.run_until(1e300),
                 lambda: dronesim.step_many([sim], 10**12)):
        with pytest.raises(ValueError, match="max_work="):
            call()
    assert sim.ticks == 0  # refused before any tick
    small = dronesim.Simulation(SCENES / "default.yaml", overrides=QUIET, max_work=2000)
    small.step(900)
    with pytest.raises(ValueError, match="over the limit of 2000"):
        small.step(200)  # 2 drones x 1100 ticks
    with pytest.raises(ValueError, match="max_output"):
        dronesim.Simulation(SCENES / "default.yaml", max_output=0)


SIGNALLED = """
import sys, time
sys.path.insert(0, {path!r})
import dronesim
sim = dronesim.Simulation({scene!r}, out_dir={out!r}, max_work=1e13, max_output=1e15)
print("stepping", flush=True)
sim.step(10**9)
"""


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_a_long_python_step_ends_on_a_signal_and_leaves_no_temporary_file(tmp_path, signame):
    import signal
    import time
    code = SIGNALLED.format(path=os.path.dirname(dronesim.__path__[0]), scene=str(SCENES / "default.yaml"), out=str(tmp_path / "o"))
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "stepping"
    time.sleep(1.0)
    assert (tmp_path / "o" / "telemetry.csv.tmp").exists()
    t0 = time.monotonic()
    p.send_signal(getattr(signal, signame))
    out, err = p.communicate(timeout=60)
    assert time.monotonic() - t0 < 30
    if signame == "SIGINT":
        assert "KeyboardInterrupt" in err
    else:
        assert p.returncode == 128 + signal.SIGTERM, err
    assert not list((tmp_path / "o").glob("*.tmp"))
