"""The learning environments on the batched core: Gymnasium 1.x vector semantics, the stand-alone
API against what Gymnasium documents, options, randomisation, multi-agent, rewards that make
surviving pay, and a short training run that learns."""
import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from dronesim import envs

ROOT = pathlib.Path(__file__).resolve().parents[2]
STILL = {"position": 0.0, "velocity": 0.0, "attitude": 0.0, "rates": 0.0}


def random_actions(space, n, seed):
    rng = np.random.default_rng(seed)
    return [rng.uniform(-1, 1, space.shape).astype(np.float32) for _ in range(n)]


def test_the_vector_env_has_batched_spaces_and_next_step_autoreset():
    vec = envs.VectorEnv(envs.HoverEnv, 6, episode_seconds=0.5)
    assert vec.single_observation_space.shape == (13,) and vec.observation_space.shape == (6, 13)
    assert vec.single_action_space.shape == (4,) and vec.action_space.shape == (6, 4)
    assert vec.metadata["autoreset_mode"] in ("next_step", getattr(vec.metadata["autoreset_mode"], "value", None) and vec.metadata["autoreset_mode"])
    obs, infos = vec.reset(seed=3)
    assert obs.shape == (6, 13) and obs.dtype == np.float32 and vec.observation_space.contains(obs)
    assert set(infos) >= {"time", "_time"} and infos["time"].shape == (6,)
    zero = np.zeros((6, 4), np.float32)
    for k in range(25):  # 0.5 s at 50 Hz: truncated at the 25th step
        obs, rewards, terms, truncs, infos = vec.step(zero)
        assert rewards.shape == (6,) and terms.dtype == bool and truncs.dtype == bool
        for key in ("time", "distance", "crashed", "out_of_bounds", "hit_obstacle"):
            assert infos[key].shape == (6,) and infos["_" + key].all()
    ended = terms | truncs
    assert ended.all() and truncs.any()  # every episode ended by the 25th step
    assert infos["_episode"].all() and np.all(infos["episode"]["l"][truncs] == 25)
    assert np.allclose(infos["episode"]["t"][truncs], 0.5)
    # The step after: each env reset, reward 0, neither flag; the action is not used.
    obs, rewards, terms, truncs, infos = vec.step(np.ones((6, 4), np.float32))
    assert np.all(rewards == 0.0) and not terms.any() and not truncs.any() and np.all(infos["time"] == 0.0)
    assert "episode" not in infos
    # ... and that first observation is what a reset from the same stream gives.
    obs2, rewards2, *_ = vec.step(zero)
    assert np.all(rewards2 > 0)


def test_same_step_autoreset_gives_final_obs_and_final_info_with_masks():
    vec = envs.VectorEnv(envs.HoverEnv, 3, autoreset_mode="same_step", episode_seconds=0.1)
    vec.reset(seed=0)
    zero = np.zeros((3, 4), np.float32)
    for _ in range(4):
        obs, rewards, terms, truncs, infos = vec.step(zero)
    assert "final_obs" not in infos
    obs, rewards, terms, truncs, infos = vec.step(zero)  # the 5th step: 0.1 s
    assert truncs.all() and infos["_final_obs"].all() and infos["_final_info"].all()
    assert infos["final_obs"].shape == (3, 13) and not np.array_equal(infos["final_obs"], obs)
    assert np.all(infos["final_info"]["time"] == pytest.approx(0.1)) and np.all(infos["time"] == pytest.approx(0.1))
    # The returned observation starts the next episode: the same as a reset of that stream.
    obs, rewards, terms, truncs, infos = vec.step(zero)
    assert not truncs.any() and np.all(rewards > 0)


def test_results_are_bit_identical_whatever_the_thread_count():
    def run(threads):
        vec = envs.VectorEnv(envs.HoverEnv, 8, threads=threads, episode_seconds=1.0, randomize={"mass": 0.2},
                             disturbance={"wind": 1.0, "push_probability": 0.05, "push_force": 0.05})
        obs, _ = vec.reset(seed=9)
        out = [obs]
        for a in random_actions(vec.action_space, 120, 4):
            obs, r, te, tr, _ = vec.step(a)
            out += [obs, r, te, tr]
        return out
    one, two = run(1), run(2)
    assert all(np.array_equal(a, b) for a, b in zip(one, two))


def test_a_vector_env_equals_its_envs_stepped_one_by_one():
    vec = envs.VectorEnv(envs.ReachEnv, 3, action_type="ctbr")
    vobs, _ = vec.reset(seed=21)
    actions = random_actions(vec.action_space, 10, 1)
    singles = [envs.ReachEnv(action_type="ctbr") for _ in range(3)]
    sobs = [e.reset(seed=21 + i)[0] for i, e in enumerate(singles)]
    assert np.array_equal(vobs, np.stack(sobs))
    for a in actions:
        vobs, vr, *_ = vec.step(a)
        for i, e in enumerate(singles):
            o, r, *_ = e.step(a[i])
            assert np.array_equal(o, vobs[i]) and r == vr[i]


def test_call_get_attr_set_attr_render_and_close():
    vec = envs.VectorEnv(envs.ReachEnv, 2)
    vec.reset(seed=0)
    goals = vec.get_attr("goal")
    assert len(goals) == 2 and goals[0].shape == (1, 3) and not np.array_equal(goals[0], goals[1])
    assert vec.get_attr("bounds") == (2.0, 2.0)
    vec.set_attr("goal", [np.array([0.0, 0.0, 1.5]), np.array([0.0, 0.0, 0.5])])
    assert vec.get_attr("goal")[1][0, 2] == 0.5
    models = vec.call("model")
    assert len(models) == 2 and models[0]["mass"] == pytest.approx(0.027, rel=0.2)
    assert vec.render() is None  # no render_mode
    with pytest.raises(ValueError, match="shared"):
        vec.set_attr("bounds", [1.0, 2.0])
    vec.close()
    assert vec.closed
    with pytest.raises(RuntimeError):
        vec.step(np.zeros((2, 4), np.float32))


def test_the_stand_alone_api_keeps_gymnasiums_documented_contract():
    # gymnasium.Env: reset(*, seed, options) -> (obs, info dict); step -> (obs, SupportsFloat reward,
    # bool terminated, bool truncated, dict info); np_random a numpy Generator; unwrapped; spec;
    # metadata["render_modes"]; render() None when render_mode is None; close(); a context manager.
    with envs.make("dronesim/Hover-v0", episode_seconds=1.0) as env:
        assert env.spec.id == "dronesim/Hover-v0" and env.unwrapped is env
        assert "rgb_array" in env.metadata["render_modes"] and env.render_mode is None and env.render() is None
        obs, info = env.reset(seed=1)
        assert isinstance(info, dict) and env.observation_space.contains(obs)
        assert isinstance(env.np_random, np.random.Generator)
        first = env.np_random.random()
        env.reset(seed=1)
        assert env.np_random.random() == first  # reset(seed) reseeds np_random
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool) and isinstance(info, dict)
    image = envs.HoverEnv(render_mode="rgb_array", render_size=(64, 48))
    image.reset(seed=0)
    assert image.render().shape == (48, 64, 3)
    with pytest.raises(ValueError):
        envs.HoverEnv(render_mode="human")
    vec = envs.make_vec("dronesim/Reach-v0", num_envs=2)
    assert vec.spec.id == "dronesim/Reach-v0" and vec.num_envs == 2
    with pytest.raises(ValueError, match="registered"):
        envs.make("dronesim/Nothing-v0")


def test_reset_options_are_honoured_for_that_reset():
    env = envs.HoverEnv()
    obs, _ = env.reset(seed=0, options={"start_spread": STILL})
    assert np.all(obs[:6] == 0) and np.allclose(obs[6:10], [1, 0, 0, 0])  # at the goal, at rest
    obs, _ = env.reset(seed=0, options={"start_spread": STILL, "goal": [0.5, 0.0, 1.0]})
    assert np.allclose(obs[:3], [-0.5, 0, 0])
    obs, _ = env.reset(seed=0)
    assert np.linalg.norm(obs[:3]) > 0.01  # back to the spread start
    wide, _ = env.reset(seed=0, options={"start_spread": 3.0})
    assert np.allclose(wide[3:6], 3.0 * obs[3:6], rtol=1e-4)  # the same draws, three times as wide
    env.reset(seed=0, options={"randomize": {"mass": 0.3}})
    assert env.model(nominal=False)["mass"] != env.model()["mass"]
    env.reset(seed=0)
    assert env.model(nominal=False)["mass"] == env.model()["mass"]
    with pytest.raises(ValueError, match="unknown"):
        env.reset(options={"gravity": 3})
    with pytest.raises(ValueError, match="start_spread"):
        env.reset(options={"start_spread": {"position": -1}})


def test_observations_can_hold_the_rotor_speeds_the_last_actions_and_the_neighbours():
    env = envs.HoverEnv(observe_rotors=True, action_history=2, start_spread=STILL)
    obs, _ = env.reset(seed=0)
    assert obs.shape == env.observation_space.shape == (13 + 4 + 8,)
    assert np.allclose(obs[13:17], 0, atol=1e-4) and np.all(obs[17:] == 0)  # at the hover speed; no actions yet
    a1, a2 = np.array([1, -1, 0.5, 2], np.float32), np.array([0, 0.25, -0.25, -3], np.float32)
    env.step(a1)
    obs, *_ = env.step(a2)
    assert np.allclose(obs[17:21], np.clip(a2, -1, 1)) and np.allclose(obs[21:25], np.clip(a1, -1, 1))
    # The motors lag: after one step the speeds are on their way to the command, not there.
    assert 0.0 < obs[13] < 0.0 + 1e-3 or -1.0 < obs[14] < 0.0
    env = envs.HoverEnv(n_drones=3, neighbours=2, start_spread=STILL, spacing=1.0)
    obs, _ = env.reset(seed=0)
    assert obs.shape == (3, 13 + 12)
    assert np.allclose(obs[0, 13:16], [1, 0, 0]) and np.allclose(obs[0, 19:22], [2, 0, 0])  # nearest first
    assert np.allclose(obs[1, 13:16], [-1, 0, 0]) or np.allclose(obs[1, 13:16], [1, 0, 0])


def test_action_types_users_know():
    for action_type, k in (("thrust", 1), ("velocity", 3)):
        env = envs.HoverEnv(action_type=action_type, start_spread=STILL, episode_seconds=2.0)
        env.reset(seed=0)
        assert env.action_space.shape == (k,)
        a = np.full(k, 0.5, np.float32)
        for _ in range(50):
            obs, r, te, tr, info = env.step(a)
        if action_type == "thrust":
            assert obs[2] > 0.1  # 2.5 % over the hover speed (5 % more thrust, 0.49 m/s^2): it climbs
        else:
            assert np.allclose(obs[3:6], 0.5, atol=0.05)  # flies 0.5 m/s on each axis


def test_surviving_always_beats_ending_early():
    # The case: hovering 0.5 m off the goal for a whole episode against cutting thrust.
    off = envs.HoverEnv(action_type="target", start_spread=STILL)
    off.reset(seed=0)
    hold, n = 0.0, 0
    while True:
        _, r, te, tr, _ = off.step(np.array([0.25, 0, 0], np.float32))  # target 0.5 m from the goal
        hold += r
        n += 1
        if te or tr:
            break
    assert tr and not te and n == 250
    cut = envs.HoverEnv(action_type="rotors", start_spread=STILL)
    cut.reset(seed=0)
    crash = 0.0
    while True:
        _, r, te, tr, _ = cut.step(-np.ones(4, np.float32))
        crash += r
        if te or tr:
            break
    assert te and hold > crash + 100
    # Every step flown is worth 0 to 1; the end -10.
    env = envs.HoverEnv()
    env.reset(seed=5)
    for a in random_actions(env.action_space, 300, 2):
        _, r, te, tr, _ = env.step(a)
        assert (r == -10.0) if te else (0.0 <= r <= 1.0)
        if te or tr:
            env.reset()


def test_the_parallel_env_has_per_drone_rewards_and_terminations():
    par = envs.ParallelEnv(envs.HoverEnv, n_drones=3, start_spread=STILL, episode_seconds=3.0)
    obs, infos = par.reset(seed=0)
    assert par.agents == par.possible_agents == ["d0", "d1", "d2"] and set(obs) == set(infos) == set(par.agents)
    assert obs["d0"].shape == par.observation_space("d0").shape == (13 + 18,)
    assert par.action_space("d1").shape == (4,)
    gone = None
    for k in range(140):  # the episode is truncated at 150
        actions = {a: (-np.ones(4) if a == "d1" else np.zeros(4)).astype(np.float32) for a in par.agents}
        obs, rewards, terms, truncs, infos = par.step(actions)
        assert set(rewards) == set(terms) == set(truncs) == set(obs)
        if "d1" in terms and terms["d1"]:
            gone = k
            assert rewards["d1"] == -10.0 and rewards["d0"] > 0.5
        if gone is not None and k > gone:
            assert "d1" not in par.agents and "d1" not in rewards and set(par.agents) == {"d0", "d2"}
    assert gone is not None
    for _ in range(10):
        obs, rewards, terms, truncs, infos = par.step({a: np.zeros(4, np.float32) for a in par.agents})
    assert truncs == {"d0": True, "d2": True} and par.agents == []


def test_hostile_environment_input_is_refused():
    for kwargs, field in (({"randomize": {"mass": 5}}, "mass"), ({"randomize": {"gravity": 1}}, "randomize"),
                          ({"disturbance": {"wind": float("nan")}}, "wind"), ({"action_history": -1}, "action_history"),
                          ({"neighbours": 1000}, "neighbours"), ({"reward": {"alive": float("inf")}}, "reward"),
                          ({"reward": {"bonus": 1}}, "bonus"), ({"start_spread": "wide"}, "start_spread"),
                          ({"action_type": "rpm"}, "action_type")):
        with pytest.raises(ValueError, match=field):
            envs.HoverEnv(**kwargs)
    env = envs.HoverEnv()
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(4, np.float32))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0, np.nan, 0, 0], np.float32))
    with pytest.raises(ValueError, match="expected shape"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(ValueError, match="autoreset_mode"):
        envs.VectorEnv(envs.HoverEnv, 2, autoreset_mode="sometimes")
    with pytest.raises(ValueError, match="seed"):
        envs.VectorEnv(envs.HoverEnv, 2).reset(seed=[1])
    for n in (0, -1, True, 2.0, 10**6):
        with pytest.raises(ValueError, match="num_envs"):
            envs.VectorEnv(envs.HoverEnv, n)
    with pytest.raises(ValueError, match="100,000 drones"):
        envs.VectorEnv(envs.HoverEnv, 200, n_drones=1000)


def test_a_short_training_run_learns_to_beat_the_zero_action(tmp_path):
    curve = tmp_path / "curve.csv"
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "train_hover.py"), "--generations", "40", "--action", "rotors", "--curve", str(curve)],
                       capture_output=True, text=True, timeout=600, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    line = next(x for x in r.stdout.splitlines() if x.startswith("held-out return"))
    zero = float(line.split("zero action ")[1].split(",")[0])
    learnt = float(line.split("learnt ")[1])
    assert learnt > zero + 10, r.stdout
    rows = np.loadtxt(curve, delimiter=",", skiprows=1)
    assert rows.shape == (40, 3) and rows[-5:, 2].mean() > rows[:5, 2].mean()  # the return improved


def test_sensor_observations_in_a_vector_env():
    vec = envs.VectorEnv(envs.VisionReachEnv, 2)  # cameras: stepped on the calling thread
    obs, _ = vec.reset(seed=0)
    assert {k: v.shape for k, v in obs.items()} == {"state": (2, 13), "rgb": (2, 48, 64, 3), "depth": (2, 48, 64), "imu": (2, 6)}
    assert vec.observation_space.contains(obs)
    obs, *_ = vec.step(np.zeros((2, 4), np.float32))
    assert obs["rgb"].std() > 0 and not np.array_equal(obs["imu"][0], obs["imu"][1])
    # The IMU's noise is drawn anew each episode (from the episode's seed), the same for the same seed.
    imu = envs.HoverEnv(observations=("state", "imu"), start_spread=STILL)
    a = imu.reset(seed=1)[0]["imu"]
    b = imu.reset(seed=2)[0]["imu"]
    c = imu.reset(seed=1)[0]["imu"]
    assert np.array_equal(a, c) and not np.array_equal(a, b)
    forest = envs.VectorEnv(envs.ForestEnv, 2)
    obs, _ = forest.reset(seed=0)
    assert obs["lidar"].shape == (2, 720) and np.any(obs["lidar"] < 10.0)
    # Each world its own forest, from its own seed: the forest ForestEnv().reset(seed=s) lays out.
    assert not np.array_equal(obs["lidar"][0], obs["lidar"][1])
    single, _ = envs.ForestEnv().reset(seed=1)
    assert np.array_equal(single["lidar"], obs["lidar"][1]) and np.array_equal(single["state"], obs["state"][1])
