// What a drone's `sensors:` list says (scenes/README.md, "Sensors"): range finders and lidars
// (ray casts through the Bullet world), an IMU (specific force and body rates with noise and
// bias random walk) and onboard cameras (RGB, depth, segmentation, drawn by the renderer).
// Every sensor is mounted in the body frame FLU (x forward, y left, z up): `position` is the
// mount point, `rpy` turns the sensor's own frame from the body's (roll about x, pitch about y,
// yaw about z, applied z-y-x). Each samples at its own rate_hz (at most physics_hz): sample k is
// taken after the physics step of tick round(k physics_hz / rate_hz), as frames are (a 30 Hz
// camera in a 1000 Hz world: every 33 or 34 ticks, 30 a second).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace YAML {
class Node;
}

namespace dronesim {

class YamlMap;

struct SensorDesc {
  enum class Type { range, lidar, imu, camera };
  Type type = Type::range;
  std::string name;
  double rate_hz = 50.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();        ///< body frame, m
  Eigen::Quaterniond q_BS = Eigen::Quaterniond::Identity();  ///< sensor frame in the body frame

  // range, lidar
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< range: the ray, body frame (unit)
  double max_range = 10.0;                                ///< m; a miss reads max_range
  double min_range = 0.0;                                 ///< m; nearer hits are ignored
  double noise_std = 0.0;                                 ///< m, white Gaussian on each reading
  int channels = 16;                                      ///< lidar: rings (elevations)
  int points_per_channel = 360;                           ///< lidar: azimuths per ring
  Eigen::Vector2d vertical_fov_deg{-15.0, 15.0};          ///< lidar: lowest and highest ring, deg
  double horizontal_fov_deg = 360.0;                      ///< lidar: azimuth span about the sensor's x, deg

  // imu (Kalibr / PX4 convention: densities per sqrt(Hz), random walks per sqrt(s))
  double accel_noise_density = 0.0;  ///< m/s^2/sqrt(Hz)
  double accel_random_walk = 0.0;    ///< m/s^3/sqrt(Hz)
  double gyro_noise_density = 0.0;   ///< rad/s/sqrt(Hz)
  double gyro_random_walk = 0.0;     ///< rad/s^2/sqrt(Hz)
  double accel_turn_on_bias = 0.0;   ///< std. dev. of the bias drawn at the start, m/s^2
  double gyro_turn_on_bias = 0.0;    ///< rad/s

  // camera
  int width = 64, height = 48;  ///< pixels
  double fov_deg = 90.0;        ///< vertical field of view
  double near = 0.05, far = 50.0;
  bool rgb = true, depth = false, segmentation = false;
  bool save = false;     ///< write its images (also with `run --sensors`)
  bool shadows = false;  ///< draw the sun's shadows in its view (a shadow pass per view)

  int rays() const { return type == Type::lidar ? channels * points_per_channel : type == Type::range ? 1 : 0; }
};

const char* to_string(SensorDesc::Type type);

/// The tick of sample k (k = 0 at tick 0).
inline long sample_tick(const SensorDesc& s, long k, double physics_hz) {
  return static_cast<long>(std::llround(static_cast<double>(k) * physics_hz / s.rate_hz));
}

/// physics_hz for read_sensors where there is no world yet (a model file's sensors).
inline constexpr double kAnyRate = 1e6;

/// A drone's (or model's) `sensors:` list at `key` of `m`, every key checked; rates at most
/// physics_hz. An entry that is a name alone (`- imu`), or a map `{from: imu, name: .., rate_hz: ..}`,
/// takes the sensor of that name from `model_sensors` (the drone's model file), with the name and
/// rate given. Throws InputError at the offending key.
std::vector<SensorDesc> read_sensors(const YamlMap& m, const char* key, double physics_hz,
                                     const std::vector<SensorDesc>& model_sensors = {});

}  // namespace dronesim
