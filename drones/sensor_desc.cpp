#include "drones/sensor_desc.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "config/yaml_map.hpp"
#include "controllers/controller.hpp"

namespace dronesim {
namespace {

/// The most rays one lidar may cast per scan, and the largest camera image side.
constexpr int kMaxLidarRays = 1 << 20;
constexpr int kMaxImageSide = 4096;

Eigen::Quaterniond from_rpy(const Eigen::Vector3d& rpy) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

double range_value(const YamlMap& s, const char* key, double fallback) {
  const double v = s.positive(key, fallback);
  if (v > 1e4) s.fail(key, "at most 10 km");
  return v;
}

SensorDesc read_sensor(const YamlMap& s, double physics_hz, std::set<std::string>& names) {
  SensorDesc d;
  const std::string type = s.string("type");
  if (type == "range") d.type = SensorDesc::Type::range;
  else if (type == "lidar") d.type = SensorDesc::Type::lidar;
  else if (type == "imu") d.type = SensorDesc::Type::imu;
  else if (type == "camera") d.type = SensorDesc::Type::camera;
  else s.fail("type", "unknown sensor type '" + type + "' (expected range, lidar, imu or camera)");
  d.name = s.string("name", type);
  if (d.name.empty() || d.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos) {
    s.fail("name", "letters, digits, '_' and '-' only (it names files and columns)");
  }
  if (!names.insert(d.name).second) s.fail("name", "duplicate sensor name '" + d.name + "' on this drone");
  const double default_rate = d.type == SensorDesc::Type::imu      ? 500.0
                              : d.type == SensorDesc::Type::lidar  ? 10.0
                              : d.type == SensorDesc::Type::camera ? 30.0
                                                                   : 50.0;
  d.rate_hz = s.positive("rate_hz", default_rate);
  if (d.rate_hz > physics_hz)
    s.fail("rate_hz", "above physics_hz (" + ctrl::format_number(physics_hz) + " Hz): a sample is taken at a tick");
  d.position = s.vec3("position", Eigen::Vector3d::Zero());
  if (d.position.norm() > 100.0) s.fail("position", "more than 100 m from the drone's centre");
  if (d.type != SensorDesc::Type::range) d.q_BS = from_rpy(s.vec3("rpy", Eigen::Vector3d::Zero()));

  switch (d.type) {
    case SensorDesc::Type::range: {
      const Eigen::Vector3d dir = s.vec3("direction", d.direction);
      if (dir.norm() < 1e-9) s.fail("direction", "must not be zero");
      d.direction = dir.normalized();
      [[fallthrough]];
    }
    case SensorDesc::Type::lidar:
      d.max_range = range_value(s, "max_range", d.max_range);
      d.min_range = s.non_negative("min_range", 0.0);
      if (d.min_range >= d.max_range) s.fail("min_range", "must be below max_range");
      d.noise_std = s.non_negative("noise_std", 0.0);
      if (d.type == SensorDesc::Type::range) break;
      d.channels = s.positive_int("channels", d.channels);
      d.points_per_channel = s.positive_int("points_per_channel", d.points_per_channel);
      if (static_cast<double>(d.channels) * d.points_per_channel > kMaxLidarRays) {
        s.fail("points_per_channel", "channels x points_per_channel is more than 2^20 rays a scan");
      }
      d.vertical_fov_deg = s.vector("vertical_fov_deg", 2, Eigen::Vector2d(d.vertical_fov_deg));
      if (!(d.vertical_fov_deg[0] <= d.vertical_fov_deg[1]) || d.vertical_fov_deg.cwiseAbs().maxCoeff() > 90.0) {
        s.fail("vertical_fov_deg", "expected [lowest, highest] elevation, from -90 to 90 degrees");
      }
      d.horizontal_fov_deg = s.positive("horizontal_fov_deg", 360.0);
      if (d.horizontal_fov_deg > 360.0) s.fail("horizontal_fov_deg", "at most 360 degrees");
      break;
    case SensorDesc::Type::imu:
      d.accel_noise_density = s.non_negative("accel_noise_density", 0.0);
      d.accel_random_walk = s.non_negative("accel_random_walk", 0.0);
      d.gyro_noise_density = s.non_negative("gyro_noise_density", 0.0);
      d.gyro_random_walk = s.non_negative("gyro_random_walk", 0.0);
      d.accel_turn_on_bias = s.non_negative("accel_turn_on_bias", 0.0);
      d.gyro_turn_on_bias = s.non_negative("gyro_turn_on_bias", 0.0);
      for (const char* k : {"accel_noise_density", "accel_random_walk", "gyro_noise_density", "gyro_random_walk", "accel_turn_on_bias",
                            "gyro_turn_on_bias"}) {
        if (s.number(k, 0.0) > 1e3) s.fail(k, "implausibly large (more than 1e3)");
      }
      break;
    case SensorDesc::Type::camera: {
      const Eigen::VectorXd size = s.vector("size", 2, Eigen::Vector2d(64, 48));
      for (int k = 0; k < 2; ++k) {
        if (size[k] != std::floor(size[k]) || size[k] < 1 || size[k] > kMaxImageSide) {
          s.fail("size", "expected [width, height], whole numbers of pixels from 1 to 4096");
        }
      }
      d.width = static_cast<int>(size[0]);
      d.height = static_cast<int>(size[1]);
      d.fov_deg = s.positive("fov_deg", d.fov_deg);
      if (d.fov_deg >= 179.0) s.fail("fov_deg", "must be below 179 degrees");
      d.near = s.positive("near", d.near);
      d.far = s.positive("far", d.far);
      if (d.far <= d.near) s.fail("far", "must be beyond near");
      if (d.far / d.near > 1e6) s.fail("far", "more than 1e6 times near (the depth buffer would have no precision left)");
      if (s.has("channels")) {
        d.rgb = d.depth = d.segmentation = false;
        const YAML::Node list = s.get("channels");
        if (!list.IsSequence() || list.size() == 0) s.fail("channels", "expected a non-empty list of rgb, depth, segmentation");
        for (std::size_t k = 0; k < list.size(); ++k) {
          const std::string c = list[k].IsScalar() ? list[k].Scalar() : "";
          bool* flag = c == "rgb" ? &d.rgb : c == "depth" ? &d.depth : c == "segmentation" ? &d.segmentation : nullptr;
          const std::string f = s.field("channels") + "[" + std::to_string(k) + "]";
          if (!flag) s.fail_at(list[k], f, "unknown channel '" + c + "' (expected rgb, depth or segmentation)");
          if (*flag) s.fail_at(list[k], f, "'" + c + "' listed twice");
          *flag = true;
        }
      }
      d.save = s.boolean("save", false);
      d.shadows = s.boolean("shadows", false);
      break;
    }
  }
  s.finish();
  return d;
}

}  // namespace

const char* to_string(SensorDesc::Type type) {
  switch (type) {
    case SensorDesc::Type::range:
      return "range";
    case SensorDesc::Type::lidar:
      return "lidar";
    case SensorDesc::Type::imu:
      return "imu";
    case SensorDesc::Type::camera:
      return "camera";
  }
  return "?";
}

std::vector<SensorDesc> read_sensors(const YamlMap& m, const char* key, double physics_hz, const std::vector<SensorDesc>& model_sensors) {
  const YAML::Node list = m.get(key);
  if (!list.IsSequence()) m.fail(key, "expected a list of sensors ({type: range|lidar|imu|camera, name: ..., ...})");
  std::vector<SensorDesc> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string field = m.field(key) + "[" + std::to_string(i) + "]";
    const bool by_name = list[i].IsScalar();
    if (!by_name && !(list[i].IsMap() && list[i]["from"])) {
      out.push_back(read_sensor(m.child(list[i], field), physics_hz, names));
      continue;
    }
    // One of the model's own sensors, by name; the map form may rename it and change its rate.
    std::optional<YamlMap> s;
    if (!by_name) s.emplace(list[i], m.file(), field);
    const std::string wanted = by_name ? list[i].Scalar() : s->string("from");
    const auto it = std::find_if(model_sensors.begin(), model_sensors.end(), [&](const SensorDesc& d) { return d.name == wanted; });
    if (it == model_sensors.end()) {
      std::string known;
      for (const SensorDesc& d : model_sensors) known += (known.empty() ? "" : ", ") + d.name;
      const std::string why =
          "the drone's model has no sensor '" + wanted + "' (" + (known.empty() ? "it has none" : "it has " + known) + ")";
      if (s) s->fail("from", why);
      m.fail_at(list[i], field, why);
    }
    SensorDesc d = *it;
    if (s) {
      d.name = s->string("name", d.name);
      d.rate_hz = s->positive("rate_hz", d.rate_hz);
      s->finish();
    }
    if (d.rate_hz > physics_hz) {
      const std::string above = " Hz, above physics_hz (" + ctrl::format_number(physics_hz) + " Hz)";
      if (s && s->has("rate_hz")) s->fail("rate_hz", ctrl::format_number(d.rate_hz) + above);
      m.fail_at(list[i], field,
                "the model's " + wanted + " samples at " + ctrl::format_number(d.rate_hz) + above + ": give {from: " + wanted +
                    ", rate_hz: ...}");
    }
    if (!names.insert(d.name).second) m.fail_at(list[i], field, "duplicate sensor name '" + d.name + "' on this drone");
    out.push_back(d);
  }
  return out;
}

}  // namespace dronesim
