// The drones' ray-cast sensors and IMUs (drones/sensor_desc.hpp describes them), sampled after
// each physics tick on their own schedules, their latest readings kept for Python and the window,
// and written beside telemetry when the run has an output folder:
//   ranges.csv  t,drone,sensor,range                   (m; a miss reads max_range)
//   imu.csv     t,drone,sensor,ax,ay,az,gx,gy,gz       (specific force m/s^2 and rates rad/s, sensor frame)
//   lidar/DRONE.SENSOR/NNNNNN.pcd                      (PCL's PCD v0.7, binary float32 x y z, sensor frame;
//                                                        misses left out; NNNNNN counts the scans)
// Each file is written under a temporary name and renamed into place by commit() (the lidar
// folder as a whole), as telemetry.csv is. Onboard cameras are drawn outside the engine
// (render/onboard.hpp), through the same SensorDesc list.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/random.hpp"
#include "engine/ray_cast.hpp"
#include "drones/sensor_desc.hpp"

namespace dronesim {

class World;

/// The latest reading of one sensor.
struct SensorReading {
  const SensorDesc* desc = nullptr;
  std::size_t drone = 0;
  std::string label;                                ///< DRONE.SENSOR
  double t = -1.0;                                  ///< s; -1 before the first sample
  long samples = 0;                                 ///< taken so far
  double range = 0.0;                               ///< range: m
  bool hit = false;                                 ///< range: something within max_range
  std::vector<float> points;                        ///< lidar: x, y, z per hit, sensor frame, m
  std::vector<float> ranges;                        ///< lidar: one per ray (channel-major, azimuth inner), max_range on a miss
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  ///< imu: specific force, sensor frame, m/s^2
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   ///< imu: rad/s, sensor frame
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero(), gyro_bias = Eigen::Vector3d::Zero();  ///< imu: the biases now
  SplitMix64 rng;
};

/// The unit ray directions of a lidar scan in its own frame, channel-major (elevations from the
/// lowest), azimuths from -fov/2 counter-clockwise (a full circle: from -180 deg, without repeating it).
std::vector<Eigen::Vector3d> lidar_directions(const SensorDesc& lidar);

class SensorSystem {
 public:
  /// Every range, lidar and IMU of the world's drones; `out_dir` "" writes nothing.
  SensorSystem(const World& world, std::uint64_t seed, const std::string& out_dir);
  ~SensorSystem();  ///< uncommitted files are removed
  SensorSystem(const SensorSystem&) = delete;
  SensorSystem& operator=(const SensorSystem&) = delete;

  bool empty() const { return readings_.empty(); }
  /// Samples the sensors due at the world's current tick (all: every one, due or not).
  void sample(const World& world, bool all = false);
  /// Back to the start (a reset): readings, noise streams and files begin again.
  void restart(const World& world);
  /// The same, with `seed` driving the noise from now on (a learning environment's new episode).
  void restart(const World& world, std::uint64_t seed) {
    seed_ = seed;
    restart(world);
  }
  void commit();

  const std::vector<SensorReading>& readings() const { return readings_; }
  /// Rays cast so far (for the benchmark's rays per second).
  long long rays_cast() const { return rays_; }

 private:
  void start_streams();
  void take(const World& world, SensorReading& r);
  void write_pcd(const SensorReading& r);

  std::uint64_t seed_;
  std::string out_dir_;
  std::vector<SensorReading> readings_;
  std::vector<std::vector<Eigen::Vector3d>> directions_;  ///< per reading: lidar ray directions
  std::FILE* ranges_ = nullptr;
  std::FILE* imu_ = nullptr;
  std::string ranges_tmp_, imu_tmp_, lidar_tmp_;
  std::string buffer_;
  std::vector<std::optional<RayHit>> hits_;  ///< a scan's, reused
  long long rays_ = 0;
};

}  // namespace dronesim
