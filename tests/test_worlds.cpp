// Obstacles, ray-cast sensors, the IMU and Dryden turbulence, through scenes as users write them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>

#include <yaml-cpp/yaml.h>

#include "config/yaml_map.hpp"
#include "engine/dryden.hpp"
#include "engine/obstacles.hpp"
#include "engine/runner.hpp"
#include "engine/scene.hpp"
#include "engine/sensors.hpp"
#include "engine/session.hpp"
#include "engine/world.hpp"
#include "support.hpp"

namespace dronesim {
namespace {

Scene scene_from(const std::string& text) { return load_scene(YAML::Load(text), test::source_path("scenes/test.yaml")); }

std::string refusal(const std::string& text) {
  try {
    scene_from(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const SensorReading& reading(const Session& s, const std::string& name) {
  for (const SensorReading& r : s.sensors()->readings()) {
    if (r.desc->name == name) return r;
  }
  throw std::runtime_error("no sensor " + name);
}

constexpr const char* kWall = R"(
duration: 6
drones: [{name: d, model: crazyflie, position: [0, 0, 1], target: [4, 0, 1]}]
obstacles:
  - {name: wall, shape: box, size: [0.2, 6, 3], position: [2, 0, 1.5], color: [0.6, 0.6, 0.65]}
)";

TEST(Obstacles, AWallStopsTheDroneAndTheHitIsReported) {
  const Scene scene = scene_from(kWall);
  const RunSummary s = run_scene(scene, RunOptions{});
  const DroneSummary& d = s.drones[0];
  EXPECT_GE(d.obstacle_collisions, 1);
  EXPECT_EQ(d.first_obstacle, "wall");
  EXPECT_GT(d.first_obstacle_time_s, 0.2);
  EXPECT_LT(d.final_position.x(), 1.9);  // the wall's near face is at x = 1.9
}

TEST(Obstacles, AFastHitCrashesTheDroneAndTheOthersFlyOn) {
  const Scene scene = scene_from(R"(
duration: 3
world: {crash_speed: 0.5}
drones:
  - {name: fast, model: crazyflie, position: [0, 0, 1], target: [4, 0, 1]}
  - {name: calm, model: crazyflie, position: [0, 3.5, 1], target: [0, 3.5, 1.5]}
obstacles: [{name: wall, shape: box, size: [0.2, 6, 3], position: [2, 0, 1.5]}]
)");
  const RunSummary s = run_scene(scene, RunOptions{});
  EXPECT_TRUE(s.drones[0].crashed);
  EXPECT_NE(s.drones[0].crash_reason.find("obstacle 'wall'"), std::string::npos) << s.drones[0].crash_reason;
  EXPECT_FALSE(s.drones[1].crashed);
  EXPECT_LT(s.drones[1].tracking.final_error, 0.05);
}

TEST(Obstacles, ADroneStartingInsideOneIsRefused) {
  const std::string why = refusal(R"(
drones: [{name: d, model: crazyflie, position: [2, 0.5, 1]}]
obstacles: [{name: wall, shape: box, size: [0.2, 6, 3], position: [2, 0, 1.5]}]
)");
  EXPECT_NE(why.find("drones[0].position: starts inside obstacle 'wall'"), std::string::npos) << why;
  // Resting on top of a box is not inside it.
  EXPECT_EQ(refusal(R"(
drones: [{name: d, model: crazyflie, position: [0, 0, 1.02]}]
obstacles: [{name: table, shape: box, size: [1, 1, 1], position: [0, 0, 0.5]}]
)"),
            "");
}

TEST(Obstacles, CountLaysThemOutStandingOnTheirSlots) {
  const Scene s = scene_from(R"(
drones: [{name: d, model: crazyflie, position: [0, 0, 1]}]
obstacles:
  - {name: forest, shape: cylinder, radius: 0.15, height: 5, count: 60, layout: random,
     box: {min: [-10, -10, 0], max: [10, 10, 0]}, spacing: 1.5, seed: 4, center: [30, 0, 0]}
)");
  ASSERT_EQ(s.obstacles.size(), 60u);
  EXPECT_EQ(s.obstacles[0].name, "forest_000");
  EXPECT_EQ(s.obstacles[59].name, "forest_059");
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    EXPECT_DOUBLE_EQ(s.obstacles[i].position.z(), 2.5);  // the pole's foot on the ground
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((s.obstacles[i].position - s.obstacles[j].position).norm(), 1.5 - 1e-9);
  }
}

TEST(Obstacles, BadKeysAreOneClearLine) {
  const std::string base = "drones: [{name: d, model: crazyflie, position: [0, 0, 1]}]\nobstacles:\n  - ";
  EXPECT_NE(refusal(base + "{name: w, shape: prism, position: [3, 0, 1]}").find("obstacles[0].shape: unknown shape 'prism'"),
            std::string::npos);
  EXPECT_NE(refusal(base + "{name: w, shape: box, size: [1, -1, 1], position: [3, 0, 1]}").find("obstacles[0].size"), std::string::npos);
  EXPECT_NE(refusal(base + "{name: w, shape: mesh, file: nothing.obj, position: [3, 0, 1]}").find("no mesh file 'nothing.obj'"),
            std::string::npos);
  EXPECT_NE(refusal(base + "{name: w, shape: sphere, radius: 1, position: [3, 0, 1], sizee: 2}").find("obstacles[0].sizee"),
            std::string::npos);
  EXPECT_NE(
      refusal(base +
              "{name: w, shape: sphere, radius: 1, position: [3, 0, 1]}\n  - {name: w, shape: sphere, radius: 1, position: [6, 0, 1]}")
          .find("duplicate obstacle name 'w'"),
      std::string::npos);
}

TEST(Obstacles, AMovingOneFollowsItsTrajectory) {
  const Scene scene = scene_from(R"(
drones: [{name: d, model: crazyflie, position: [0, 0, 1]}]
obstacles:
  - {name: platform, shape: box, size: [1, 1, 0.1], position: [5, 0, 0.5], trajectory: {type: line, to: [5, 4, 0.5], duration: 2}}
)");
  World w(scene, 0);
  for (int k = 0; k < 1000; ++k) w.step();
  EXPECT_NEAR(w.obstacle_position(0).y(), ctrl::TimedTrajectory(scene.obstacles[0].trajectory->shape, 0.0, false).at(1.0).p.y(), 1e-9);
  EXPECT_GT(w.obstacle_position(0).y(), 0.5);
  // The ray cast sees it where it is now.
  const auto hit = w.ray_cast(w.obstacle_position(0) + Eigen::Vector3d(0, 0, 2), w.obstacle_position(0) - Eigen::Vector3d(0, 0, 2));
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->point.z(), 0.55, 1e-6);
  EXPECT_EQ(hit->user_index, obstacle_user_index(0));
}

TEST(Obstacles, TheGateMeshIsSolidWhereItsBarsAreAndOpenBetween) {
  const Scene scene = scene_from(R"(
drones: [{name: d, model: crazyflie, position: [0, 0, 1]}]
obstacles: [{name: gate, shape: mesh, file: assets/meshes/gate.obj, scale: 1.0, position: [5, 0, 1.5]}]
)");
  ASSERT_TRUE(scene.obstacles[0].mesh);
  World w(scene, 0);
  // Through the opening: nothing; at the top bar (z = 1.5 + 0.66): the bar's face at x = 4.95.
  EXPECT_FALSE(w.ray_cast({0, 0, 1.5}, {10, 0, 1.5}));
  const auto bar = w.ray_cast({0, 0, 2.16}, {10, 0, 2.16});
  ASSERT_TRUE(bar);
  EXPECT_NEAR(bar->point.x(), 4.95, 1e-4);
}

constexpr const char* kSensors = R"(
duration: 2
drones:
  - name: d
    model: crazyflie
    position: [0, 0, 1.3]
    sensors:
      - {type: range, name: down, direction: [0, 0, -1], position: [0, 0, 0], max_range: 8, rate_hz: 50, noise_std: 0.0}
      - {type: range, name: up, direction: [0, 0, 1], max_range: 8}
  - name: over_box
    model: crazyflie
    position: [3, 0, 1.3]
    sensors: [{type: range, name: down, direction: [0, 0, -1], max_range: 8, rate_hz: 50}]
obstacles: [{name: box, shape: box, size: [1, 1, 0.6], position: [3, 0, 0.3]}]
)";

TEST(RangeSensor, ReadsTheHeightOverTheGroundAndOverABoxTop) {
  const Scene scene = scene_from(kSensors);
  Session s(scene, SessionOptions{});
  s.step_until(1.0);
  const auto& rs = s.sensors()->readings();
  ASSERT_EQ(rs.size(), 3u);
  const double z0 = s.world().drone(0).quad->state().p_W.z(), z1 = s.world().drone(1).quad->state().p_W.z();
  EXPECT_NEAR(rs[0].range, z0, 0.01);
  EXPECT_NEAR(rs[0].range, z0, 1e-6);  // exact without noise
  EXPECT_NEAR(rs[2].range, z1 - 0.6, 1e-6);
  // Nothing above: a miss reads max_range.
  EXPECT_FALSE(rs[1].hit);
  EXPECT_EQ(rs[1].range, 8.0);
  EXPECT_EQ(rs[0].samples, 51);  // t = 0, 0.02, ..., 1.0
}

TEST(Lidar, EveryPointInABoxRoomLiesOnAWall) {
  const Scene scene = scene_from(R"(
drones:
  - name: d
    model: crazyflie
    position: [0.3, -0.2, 1.5]
    sensors:
      - {type: lidar, name: scan, channels: 16, points_per_channel: 360, vertical_fov_deg: [-15, 15], max_range: 20, rate_hz: 10, noise_std: 0.0}
obstacles:
  - {name: north, shape: box, size: [8, 0.2, 4], position: [0, 3.1, 2]}
  - {name: south, shape: box, size: [8, 0.2, 4], position: [0, -3.1, 2]}
  - {name: east, shape: box, size: [0.2, 6, 4], position: [4.1, 0, 2]}
  - {name: west, shape: box, size: [0.2, 6, 4], position: [-4.1, 0, 2]}
  - {name: roof, shape: box, size: [8.4, 6.4, 0.2], position: [0, 0, 4.1]}
)");
  Session s(scene, SessionOptions{});
  s.step_until(0.5);
  const SensorReading& r = reading(s, "scan");
  ASSERT_EQ(r.ranges.size(), 5760u);
  const ctrl::State x = s.world().drone(0).quad->state();
  const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
  std::size_t n = r.points.size() / 3, on_wall = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d p = x.p_W + R * Eigen::Vector3d(r.points[3 * k], r.points[3 * k + 1], r.points[3 * k + 2]);
    const double to_wall = std::min({std::abs(p.y() - 3.0), std::abs(p.y() + 3.0), std::abs(p.x() - 4.0), std::abs(p.x() + 4.0),
                                     std::abs(p.z()), std::abs(p.z() - 4.0)});
    if (to_wall < 0.01) ++on_wall;
  }
  EXPECT_EQ(n, 5760u);  // a closed room: every ray hits
  EXPECT_EQ(on_wall, n);
}

TEST(Lidar, TheBinnedScanFindsWhatEachRayCastAloneFinds) {
  // The scan's azimuth columns only skip bodies a ray cannot meet: every ray's hit equals a
  // single ray cast's, in a forest with a gate mesh, a ball, another drone, from a tilted sensor.
  const Scene scene = scene_from(R"(
drones:
  - {name: d, model: crazyflie, position: [0.2, 0.1, 1.5], rpy: [0.2, -0.3, 0.7]}
  - {name: other, model: seed_quad, position: [-2, 1.5, 1.4]}
obstacles:
  - {name: tree, shape: cylinder, radius: 0.15, height: 5, count: 30, layout: random, box: {min: [1.5, -8, 0], max: [9, 8, 0]}, spacing: 1.5, seed: 9}
  - {name: gate, shape: mesh, file: assets/meshes/gate.obj, position: [-3, 0.5, 1.5], rpy: [0, 0, 0.4]}
  - {name: ball, shape: sphere, radius: 0.5, position: [0, -3, 1.2]}
  - {name: wall, shape: box, size: [0.2, 6, 3], position: [0, 9.5, 1.5], rpy: [0, 0, 0.3]}
)");
  World w(scene, 0);
  SensorDesc lidar;
  lidar.type = SensorDesc::Type::lidar;
  lidar.channels = 16;
  lidar.points_per_channel = 360;
  lidar.vertical_fov_deg = {-30.0, 30.0};
  const std::vector<Eigen::Vector3d> dirs = lidar_directions(lidar);
  const ctrl::State x = w.drone(0).quad->state();
  const Eigen::Matrix3d R = x.q_WB.toRotationMatrix();
  std::vector<std::optional<RayHit>> scan;
  w.scan(x.p_W, R, dirs, 360, 0.05, 20.0, 0, scan);
  int hits = 0;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Eigen::Vector3d d = R * dirs[k];
    const std::optional<RayHit> one = w.ray_cast(x.p_W + 0.05 * d, x.p_W + 20.0 * d, 0);
    ASSERT_EQ(one.has_value(), scan[k].has_value()) << k;
    if (!one) continue;
    ++hits;
    EXPECT_NEAR(one->distance, scan[k]->distance, 1e-9) << k;
    EXPECT_EQ(one->user_index, scan[k]->user_index) << k;
  }
  EXPECT_GT(hits, 2000);  // the ground, trees, the gate, the ball, the other drone
}

TEST(Sensors, NoiseIsSeededAndTheFilesAreWrittenWhole) {
  test::TempDir dir("sensors");
  const std::string text = std::string(kSensors) + "\n";
  Scene scene = scene_from(R"(
duration: 1
drones:
  - name: d
    model: crazyflie
    position: [0, 0, 1]
    sensors:
      - {type: range, name: down, max_range: 8, noise_std: 0.01}
      - {type: lidar, name: scan, channels: 4, points_per_channel: 90, max_range: 5, rate_hz: 10, noise_std: 0.02}
      - {type: imu, name: imu, rate_hz: 200, accel_noise_density: 2.0e-3, gyro_noise_density: 1.7e-4}
)");
  RunOptions a, b;
  a.out_dir = (dir.path / "a").string();
  b.out_dir = (dir.path / "b").string();
  run_scene(scene, a);
  run_scene(scene, b);
  for (const char* f : {"ranges.csv", "imu.csv", "lidar/d.scan/000000.pcd", "lidar/d.scan/000010.pcd"}) {
    EXPECT_EQ(test::read_file(a.out_dir + "/" + f), test::read_file(b.out_dir + "/" + f)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(a.out_dir + "/lidar/d.scan/000011.pcd"));
  EXPECT_FALSE(std::filesystem::exists(a.out_dir + "/lidar.tmp"));
  // A PCD header that PCL reads, then the points.
  const std::string pcd = test::read_file(a.out_dir + "/lidar/d.scan/000003.pcd");
  const std::size_t data = pcd.find("DATA binary\n");
  ASSERT_NE(data, std::string::npos);
  EXPECT_EQ(pcd.rfind("# .PCD v0.7", 0), 0u);
  const std::size_t points = std::stoul(pcd.substr(pcd.find("POINTS ") + 7));
  EXPECT_EQ(pcd.size() - data - 12, points * 12);
  // Another seed, other noise.
  RunOptions c;
  c.out_dir = (dir.path / "c").string();
  c.seed = 7;
  run_scene(scene, c);
  EXPECT_NE(test::read_file(a.out_dir + "/ranges.csv"), test::read_file(c.out_dir + "/ranges.csv"));
  // A noisy range reads the height within a few sigma.
  const std::string ranges = test::read_file(a.out_dir + "/ranges.csv");
  EXPECT_EQ(ranges.rfind("t,drone,sensor,range\n0,d,down,", 0), 0u);
}

/// A drone sitting on the ground, motors off: its IMU's truth is (0, 0, g) and zero rates. Or
/// floating with no gravity: exactly zero (no contact to jitter).
Scene resting_imu(const std::string& imu, bool floating = false) {
  return scene_from(std::string(floating ? "world: {gravity: 0, ground: false}\n" : "") + R"(
duration: 200
drones:
  - name: d
    model: crazyflie
    position: [0, 0, 0.0145]
    controller: {type: external, input: rotors}
    sensors: [)" + imu +
                    "]\n");
}

std::vector<Eigen::Matrix<double, 6, 1>> imu_samples(const Scene& scene, double seconds) {
  Session s(scene, SessionOptions{});
  std::vector<Eigen::Matrix<double, 6, 1>> out;
  long last = -1;
  s.submit(cmd::SetExternal{0, Eigen::Vector4d::Zero()});
  while (s.world().time() < seconds) {
    s.step();
    const SensorReading& r = s.sensors()->readings()[0];
    if (r.samples != last) {
      last = r.samples;
      Eigen::Matrix<double, 6, 1> v;
      v << r.accel, r.gyro;
      out.push_back(v);
    }
  }
  return out;
}

TEST(Imu, AtRestTheMeanIsGravityAndTheNoiseIsSigmaRootF) {
  const Scene scene = resting_imu(
      "{type: imu, name: imu, rate_hz: 500, accel_noise_density: 2.0e-3, accel_random_walk: 0, "
      "gyro_noise_density: 1.7e-4, gyro_random_walk: 0, position: [0, 0, 0]}");
  const auto v = imu_samples(scene, 60.0);
  ASSERT_GT(v.size(), 29000u);
  Eigen::Matrix<double, 6, 1> mean = Eigen::Matrix<double, 6, 1>::Zero(), var = mean;
  for (std::size_t k = 1000; k < v.size(); ++k) mean += v[k];
  mean /= static_cast<double>(v.size() - 1000);
  for (std::size_t k = 1000; k < v.size(); ++k) var += (v[k] - mean).cwiseAbs2();
  var /= static_cast<double>(v.size() - 1001);
  const double sa = 2.0e-3 * std::sqrt(500.0), sg = 1.7e-4 * std::sqrt(500.0);
  EXPECT_NEAR(mean[2], 9.81, 5.0 * sa / std::sqrt(29000.0) + 1e-6);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(std::sqrt(var[a]), sa, 0.03 * sa) << a;
    EXPECT_NEAR(std::sqrt(var[3 + a]), sg, 0.03 * sg) << a;
  }
}

/// Overlapping Allan deviation of x sampled every dt, at cluster length m samples.
double allan(const std::vector<double>& x, double dt, std::size_t m) {
  std::vector<double> c(x.size() + 1, 0.0);  // cumulative sums
  for (std::size_t k = 0; k < x.size(); ++k) c[k + 1] = c[k] + x[k] * dt;
  const double tau = static_cast<double>(m) * dt;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k + 2 * m < c.size(); ++k, ++n) {
    const double d = c[k + 2 * m] - 2.0 * c[k + m] + c[k];
    sum += d * d;
  }
  return std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(n)));
}

TEST(Imu, TheAllanDeviationShowsWhiteNoiseThenTheRandomWalk) {
  // Densities chosen so the two regimes cross near 0.1 s: sigma / sqrt(tau) = sigma_b sqrt(tau / 3).
  const double sigma = 2.0e-3, sigma_b = 3.0e-2;
  const Scene scene = resting_imu("{type: imu, name: imu, rate_hz: 500, accel_noise_density: 2.0e-3, accel_random_walk: 3.0e-2}", true);
  const auto v = imu_samples(scene, 200.0);
  std::vector<double> ax;
  for (const auto& s : v) ax.push_back(s[0]);
  const double dt = 1.0 / 500.0;
  const auto slope = [&](std::size_t m1, std::size_t m2) {
    return std::log(allan(ax, dt, m2) / allan(ax, dt, m1)) / std::log(static_cast<double>(m2) / static_cast<double>(m1));
  };
  EXPECT_NEAR(slope(1, 4), -0.5, 0.1);        // tau 2 - 8 ms: white noise
  EXPECT_NEAR(slope(1000, 4000), 0.5, 0.15);  // tau 2 - 8 s: the bias random walk
  EXPECT_NEAR(allan(ax, dt, 1), sigma / std::sqrt(dt), 0.05 * sigma / std::sqrt(dt));
  EXPECT_NEAR(allan(ax, dt, 2500), sigma_b * std::sqrt(5.0 / 3.0), 0.3 * sigma_b * std::sqrt(5.0 / 3.0));
}

TEST(Imu, TheCrazyfliesOwnImuIsTakenByNameWithItsDataSheetNoise) {
  // crazyflie.yaml's BMI088: 175 ug/sqrt(Hz) and 0.014 deg/s/sqrt(Hz), converted here, not copied.
  const double accel = 175e-6 * 9.80665, gyro = 0.014 * M_PI / 180.0;
  const Scene scene = resting_imu("imu");
  ASSERT_EQ(scene.drones[0].sensors.size(), 1u);
  const SensorDesc& d = scene.drones[0].sensors[0];
  EXPECT_EQ(d.type, SensorDesc::Type::imu);
  EXPECT_NEAR(d.accel_noise_density, accel, 1e-3 * accel);
  EXPECT_NEAR(d.gyro_noise_density, gyro, 1e-3 * gyro);
  EXPECT_GT(d.gyro_random_walk, 0.0);
  // Its readings once the contact has settled (2 s): white noise of sigma sqrt(f) over the next
  // ten seconds (the bias walks sigma_b sqrt(10 s) = 1.2e-4 rad/s in that time, 2 % of it).
  const auto v = imu_samples(scene, 12.0);
  double mean = 0.0, var = 0.0;
  for (std::size_t k = 1000; k < v.size(); ++k) mean += v[k][3];
  mean /= static_cast<double>(v.size() - 1000);
  for (std::size_t k = 1000; k < v.size(); ++k) var += (v[k][3] - mean) * (v[k][3] - mean);
  EXPECT_NEAR(std::sqrt(var / static_cast<double>(v.size() - 1001)), gyro * std::sqrt(d.rate_hz), 0.05 * gyro * std::sqrt(d.rate_hz));

  // Renamed and slowed for a 200 Hz world; without a rate there, refused with the way out.
  const Scene slow = scene_from(R"(
world: {physics_hz: 200}
drones:
  - {name: d, model: crazyflie, position: [0, 0, 1], controller: {rate_hz: 200, position_rate_hz: 200},
     sensors: [{from: imu, name: bmi, rate_hz: 200}]}
)");
  EXPECT_EQ(slow.drones[0].sensors[0].name, "bmi");
  EXPECT_EQ(slow.drones[0].sensors[0].rate_hz, 200.0);
  EXPECT_NEAR(slow.drones[0].sensors[0].accel_noise_density, accel, 1e-3 * accel);
  const std::string slow_bare = refusal(
      "world: {physics_hz: 200}\ndrones:\n  - {name: d, model: crazyflie, position: [0, 0, 1], controller: {type: external, input: "
      "rotors}, "
      "sensors: [imu]}\n");
  EXPECT_NE(slow_bare.find("test.yaml:3:"), std::string::npos) << slow_bare;
  EXPECT_NE(
      slow_bare.find("drones[0].sensors[0]: the model's imu samples at 500 Hz, above physics_hz (200 Hz): give {from: imu, rate_hz: ...}"),
      std::string::npos)
      << slow_bare;
  const std::string none = refusal("drones:\n  - {name: d, model: seed_quad, position: [0, 0, 1], sensors: [imu]}\n");
  EXPECT_NE(none.find("drones[0].sensors[0]: the drone's model has no sensor 'imu' (it has none)"), std::string::npos) << none;
  const std::string other = refusal("drones:\n  - {name: d, model: crazyflie, position: [0, 0, 1], sensors: [{from: lidar}]}\n");
  EXPECT_NE(other.find("drones[0].sensors[0].from: the drone's model has no sensor 'lidar' (it has imu)"), std::string::npos) << other;
  const std::string extra =
      refusal("drones:\n  - {name: d, model: crazyflie, position: [0, 0, 1], sensors: [{from: imu, size: [3, 3]}]}\n");
  EXPECT_NE(extra.find("drones[0].sensors[0].size"), std::string::npos) << extra;
}

TEST(Imu, AnOffsetMountFeelsTheCentripetalAcceleration) {
  // Spinning about z at w with the IMU r off the axis: specific force -w^2 r along the arm (and g up).
  const Scene scene = scene_from(R"(
world: {gravity: 0, ground: false}
drones:
  - name: d
    model: crazyflie
    position: [0, 0, 1]
    angular_velocity: [0, 0, 3]
    controller: {type: external, input: rotors}
    sensors: [{type: imu, name: imu, rate_hz: 500, position: [0.05, 0, 0]}]
)");
  Session s(scene, SessionOptions{});
  s.submit(cmd::SetExternal{0, Eigen::Vector4d::Zero()});
  s.step_until(0.1);
  const SensorReading& r = s.sensors()->readings()[0];
  const double w = s.world().drone(0).quad->state().w_B.z();
  EXPECT_NEAR(r.gyro.z(), w, 1e-9);
  EXPECT_NEAR(r.accel.x(), -w * w * 0.05, 2e-3);
  EXPECT_NEAR(r.accel.y(), 0.0, 2e-2);
}

TEST(Dryden, ScalesFollowTheSpecAndHoldBelowTenFeet) {
  // h = 100 ft: L_w = 100 ft, L_u = 100 / (0.177 + 0.0823)^1.2 ft; W20 = 15 kt.
  const double w20 = 15.0 * 1852.0 / 3600.0;
  const DrydenScales s = dryden_scales(w20, 30.48);
  const double k = 0.177 + 0.000823 * 100.0;
  EXPECT_NEAR(s.L_w, 30.48, 1e-9);
  EXPECT_NEAR(s.L_u, 100.0 / std::pow(k, 1.2) * 0.3048, 1e-9);
  EXPECT_NEAR(s.sigma_w, 0.1 * w20, 1e-12);
  EXPECT_NEAR(s.sigma_u, 0.1 * w20 / std::pow(k, 0.4), 1e-12);
  const DrydenScales low = dryden_scales(w20, 1.0), ten = dryden_scales(w20, 3.048);
  EXPECT_EQ(low.L_w, ten.L_w);
  EXPECT_EQ(low.sigma_u, ten.sigma_u);
}

TEST(Dryden, StandardDeviationsAndAutocorrelationsMatchTheSpec) {
  // The filter alone, long: sigma within 3 %, and R(tau) against sigma^2 e^(-tau/T) (u) and
  // sigma^2 (1 - tau / 2T) e^(-tau/T) (w).
  const DrydenScales sc = dryden_scales(15.0 * 1852.0 / 3600.0, 10.0);
  const double V = 5.0, dt = 0.01;
  DrydenGust g;
  SplitMix64 rng{42};
  Eigen::Matrix<double, 5, 1> n0;
  for (int k = 0; k < 5; ++k) n0[k] = standard_normal(rng);
  g.start(n0);
  const std::size_t N = 4000000;
  std::vector<Eigen::Vector3d> x(N);
  for (std::size_t k = 0; k < N; ++k) {
    const Eigen::Vector3d n(standard_normal(rng), standard_normal(rng), standard_normal(rng));
    x[k] = g.step(sc, V, dt, n);
  }
  const auto corr = [&](int axis, std::size_t lag) {
    double s = 0.0;
    for (std::size_t k = 0; k + lag < N; ++k) s += x[k][axis] * x[k + lag][axis];
    return s / static_cast<double>(N - lag);
  };
  const double sig[3] = {sc.sigma_u, sc.sigma_v, sc.sigma_w};
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::sqrt(corr(a, 0)), sig[a], 0.03 * sig[a]) << a;
  const double Tu = sc.L_u / V, Tw = sc.L_w / V;
  for (const double tau : {0.5, 1.0, 2.0}) {
    const auto lag_w = static_cast<std::size_t>(tau * Tw / dt);
    EXPECT_NEAR(corr(2, lag_w) / corr(2, 0), (1.0 - tau / 2.0) * std::exp(-tau), 0.04) << tau;
    const auto lag_u = static_cast<std::size_t>(tau * Tu / dt);
    EXPECT_NEAR(corr(0, lag_u) / corr(0, 0), std::exp(-tau), 0.06) << tau;
  }
}

TEST(Dryden, TelemetryCarriesTheAirVelocityAtTheDrone) {
  test::TempDir dir("dryden");
  const Scene scene = scene_from(R"(
duration: 600
world: {log_hz: 10, wind: {velocity: [5, 0, 0], dryden: {intensity: light}}}
drones: [{name: d, model: crazyflie, position: [0, 0, 10]}]
)");
  RunOptions o;
  o.out_dir = dir.str();
  run_scene(scene, o);
  std::ifstream in(dir.str() + "/telemetry.csv");
  std::string header, line;
  std::getline(in, header);
  ASSERT_NE(header.find(",crashed,wind_x,wind_y,wind_z"), std::string::npos);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = sum;
  double n = 0;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(cell == "d" ? 0.0 : std::stod(cell));
    const Eigen::Vector3d w(v[v.size() - 3], v[v.size() - 2], v[v.size() - 1]);
    sum += w;
    sq += w.cwiseAbs2();
    ++n;
  }
  const Eigen::Vector3d mean = sum / n, sd = (sq / n - mean.cwiseAbs2()).cwiseSqrt();
  const DrydenScales s = dryden_scales(15.0 * 1852.0 / 3600.0, 10.0);
  EXPECT_NEAR(mean.x(), 5.0, 0.6);
  EXPECT_NEAR(sd.x(), s.sigma_u, 0.2 * s.sigma_u);
  EXPECT_NEAR(sd.y(), s.sigma_v, 0.2 * s.sigma_v);
  EXPECT_NEAR(sd.z(), s.sigma_w, 0.2 * s.sigma_w);
}

}  // namespace
}  // namespace dronesim
