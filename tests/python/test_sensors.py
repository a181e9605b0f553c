"""Obstacles and sensors from Python: Simulation.sensors() and obstacles(), the render views, and
the environments' sensor observations (ForestEnv)."""
from pathlib import Path

import numpy as np
import pytest

import dronesim
from dronesim import envs

SCENES = Path(__file__).resolve().parents[2] / "scenes"

ROOM = """name: pyroom
duration: 2
drones:
  - name: d
    model: crazyflie
    position: [0, 0, 1.2]
    sensors:
      - {type: range, name: down, direction: [0, 0, -1], max_range: 8, rate_hz: 50}
      - {type: lidar, name: scan, channels: 4, points_per_channel: 36, vertical_fov_deg: [-5, 5], max_range: 20, rate_hz: 10}
      - {type: imu, name: imu, rate_hz: 500}
      - {type: camera, name: fpv, size: [32, 24], fov_deg: 60, rate_hz: 30, channels: [rgb, depth, segmentation]}
obstacles:
  - {name: wall, shape: box, size: [0.2, 20, 4], position: [3.1, 0, 2]}
  - {name: crate, shape: box, size: [1, 1, 0.5], position: [-3, 0, 0.25]}
"""


def room():
    return dronesim.Simulation(str(SCENES / "x.yaml"), text=ROOM)


def test_sensors_give_numpy_readings_of_the_geometry():
    sim = room()
    sim.step(200)
    r = sim.sensors()["d"]
    z = sim.state()["position"][0, 2]
    assert r["down"]["range"] == pytest.approx(z, abs=1e-6) and r["down"]["hit"]
    lidar = r["scan"]
    assert lidar["ranges"].shape == (4, 36) and lidar["ranges"].dtype == np.float32
    assert lidar["points"].shape[1] == 3
    # Azimuth 0 (index 18 of a full circle from -180 deg) looks at the wall 3 m ahead.
    assert lidar["ranges"][1, 18] == pytest.approx(3.0 / np.cos(np.radians(5 / 3)), abs=0.02)
    assert r["imu"]["imu"].shape == (6,) and r["imu"]["accel"][2] == pytest.approx(9.81, abs=0.3)
    cam = r["fpv"]
    assert cam["rgb"].shape == (24, 32, 3) and cam["rgb"].dtype == np.uint8
    assert cam["depth"].shape == (24, 32) and cam["depth"].dtype == np.float32
    assert cam["segmentation"].dtype == np.int32
    assert cam["depth"][12, 16] == pytest.approx(3.0, abs=0.01)
    wall = [o for o in sim.obstacles() if o["name"] == "wall"][0]
    assert cam["segmentation"][12, 16] == wall["id"]
    assert wall["shape"] == "box" and wall["size"] == (0.2, 20, 4)


def test_render_gives_depth_and_segmentation_and_an_up_vector():
    sim = room()
    plain = sim.render((64, 48), camera={"position": [0, 0, 1.2], "look_at": [3, 0, 1.2]})
    assert plain.shape == (48, 64, 3)
    views = sim.render((64, 48), camera={"position": [0, 0, 1.2], "look_at": [3, 0, 1.2], "up": [0, 1, 1], "targets": False},
                       depth=True, segmentation=True)
    assert set(views) == {"rgb", "depth", "segmentation"}
    assert views["depth"][24, 32] == pytest.approx(3.0, abs=0.01)
    level = sim.render((64, 48), camera={"position": [0, 0, 1.2], "look_at": [3, 0, 1.2]}, segmentation=True)["segmentation"]
    # Rolled 45 degrees: the wall's bottom edge (its foot on the ground) is no longer level.
    rows = lambda seg, x: int(np.argmax(seg[:, x] == 1))  # noqa: E731  first ground row from the top
    assert abs(rows(level, 5) - rows(level, 58)) <= 1
    assert abs(rows(views["segmentation"], 5) - rows(views["segmentation"], 58)) > 10
    with pytest.raises(ValueError):
        sim.render((64, 48), camera={"up": [0, 0, 0]})


def test_a_lidar_observation_and_a_collision_ending_the_forest_episode():
    env = envs.ForestEnv()
    obs, info = env.reset(seed=3)
    assert set(obs) == {"state", "lidar"}
    assert obs["lidar"].shape == (8 * 90,) and env.observation_space["lidar"].shape == (720,)
    assert np.all(obs["lidar"] <= 10.0) and np.any(obs["lidar"] < 10.0)  # it sees poles
    assert env.render() is None  # no render_mode
    # Straight at the goal on a target action: through the forest, until a pole or the goal.
    ended = None
    for _ in range(1000):
        obs, reward, terminated, truncated, info = env.step(np.zeros(3, np.float32))
        if terminated or truncated:
            ended = info
            break
    assert ended is not None
    assert ended["hit_obstacle"] or ended["distance"] < 0.2 or truncated
    env.close()


def test_observations_are_checked():
    with pytest.raises(ValueError):
        envs.HoverEnv(observations=("state", "sonar"))
    env = envs.HoverEnv(observations=("state", "imu", "range"))
    obs, _ = env.reset(seed=0)
    assert obs["imu"].shape == (6,) and obs["range"].shape == (1,)
    assert obs["range"][0] == pytest.approx(1.0, abs=0.05)
    env.close()


def test_obstacles_are_added_moved_and_removed_between_steps():
    sim = room()
    sim.step(10)
    assert sim.sensors()["d"]["down"]["range"] == pytest.approx(sim.state()["position"][0, 2], abs=1e-3)
    # A box put under the drone: the range finder reads its top at the next sample.
    assert sim.add_obstacle({"name": "step", "shape": "box", "size": [1, 1, 0.4], "position": [0, 0, 0.2]}) == ["step"]
    sim.step(20)
    z = sim.state()["position"][0, 2]
    assert sim.sensors()["d"]["down"]["range"] == pytest.approx(z - 0.4, abs=1e-3)
    names = [o["name"] for o in sim.obstacles()]
    assert names == ["wall", "crate", "step"]
    sim.move_obstacle("step", [0, 0, 0.1])
    sim.step(20)
    assert sim.sensors()["d"]["down"]["range"] == pytest.approx(sim.state()["position"][0, 2] - 0.3, abs=1e-3)
    sim.remove_obstacle("step")
    sim.step(20)
    assert sim.sensors()["d"]["down"]["range"] == pytest.approx(sim.state()["position"][0, 2], abs=1e-3)
    with pytest.raises(ValueError):
        sim.remove_obstacle("step")
    with pytest.raises(ValueError):
        sim.add_obstacle({"name": "wall", "shape": "sphere", "radius": 1, "position": [0, 5, 1]})
    with pytest.raises(dronesim.SceneError):
        sim.add_obstacle({"name": "x", "shape": "prism", "position": [0, 5, 1]})


def test_the_vision_env_observes_its_camera_and_imu():
    env = envs.VisionReachEnv()
    obs, _ = env.reset(seed=1)
    assert obs["rgb"].shape == (48, 64, 3) and obs["rgb"].dtype == np.uint8
    assert obs["depth"].shape == (48, 64) and obs["imu"].shape == (6,)
    assert env.observation_space.contains(obs)
    obs, *_ = env.step(env.action_space.sample())
    assert obs["rgb"].std() > 0  # a real image: sky and ground
    env.close()
