#include "engine/sensors.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/telemetry.hpp"
#include "engine/world.hpp"

namespace dronesim {
namespace fs = std::filesystem;

namespace {

std::FILE* open_or_throw(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  return f;
}

/// The stream number of sensor k of drone i (drones' gust streams are 1 + i).
std::uint64_t sensor_stream(std::size_t drone, std::size_t k) { return (std::uint64_t{1} << 40) + 64 * drone + k; }

}  // namespace

std::vector<Eigen::Vector3d> lidar_directions(const SensorDesc& s) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(s.rays()));
  const double lo = s.vertical_fov_deg[0] * M_PI / 180.0, hi = s.vertical_fov_deg[1] * M_PI / 180.0;
  const double fov = s.horizontal_fov_deg * M_PI / 180.0;
  const bool full = s.horizontal_fov_deg >= 360.0;
  const int n = s.points_per_channel;
  for (int c = 0; c < s.channels; ++c) {
    const double el = s.channels == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * c / (s.channels - 1);
    for (int j = 0; j < n; ++j) {
      // A full circle has n equal steps (the last does not repeat the first); a sector spans its
      // edges with n points.
      const double az = full ? -M_PI + 2.0 * M_PI * j / n : (n == 1 ? 0.0 : -0.5 * fov + fov * j / (n - 1));
      out.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  return out;
}

SensorSystem::SensorSystem(const World& world, std::uint64_t seed, const std::string& out_dir) : seed_(seed), out_dir_(out_dir) {
  bool any_range = false, any_imu = false, any_lidar = false;
  for (std::size_t i = 0; i < world.size(); ++i) {
    for (const SensorDesc& s : world.drone(i).desc->sensors) {
      if (s.type == SensorDesc::Type::camera) continue;
      SensorReading r;
      r.desc = &s;
      r.drone = i;
      r.label = world.drone(i).desc->name + "." + s.name;
      readings_.push_back(std::move(r));
      directions_.push_back(s.type == SensorDesc::Type::lidar ? lidar_directions(s) : std::vector<Eigen::Vector3d>{});
      any_range = any_range || s.type == SensorDesc::Type::range;
      any_imu = any_imu || s.type == SensorDesc::Type::imu;
      any_lidar = any_lidar || s.type == SensorDesc::Type::lidar;
    }
  }
  start_streams();
  if (out_dir_.empty()) return;
  if (any_range) {
    ranges_tmp_ = out_dir_ + "/ranges.csv.tmp";
    ranges_ = open_or_throw(ranges_tmp_);
    std::fputs("t,drone,sensor,range\n", ranges_);
  }
  if (any_imu) {
    imu_tmp_ = out_dir_ + "/imu.csv.tmp";
    imu_ = open_or_throw(imu_tmp_);
    std::fputs("t,drone,sensor,ax,ay,az,gx,gy,gz\n", imu_);
  }
  if (any_lidar) {
    lidar_tmp_ = out_dir_ + "/lidar.tmp";
    fs::remove_all(lidar_tmp_);
    fs::create_directories(lidar_tmp_);
  }
}

SensorSystem::~SensorSystem() {
  for (std::FILE* f : {ranges_, imu_}) {
    if (f) std::fclose(f);
  }
  if (ranges_) std::remove(ranges_tmp_.c_str());
  if (imu_) std::remove(imu_tmp_.c_str());
  if (!lidar_tmp_.empty()) {
    std::error_code ec;
    fs::remove_all(lidar_tmp_, ec);
  }
}

void SensorSystem::start_streams() {
  std::size_t k = 0, last_drone = static_cast<std::size_t>(-1);
  for (SensorReading& r : readings_) {
    k = r.drone == last_drone ? k + 1 : 0;
    last_drone = r.drone;
    r.rng.seed(stream_seed(seed_, sensor_stream(r.drone, k)));
    r.t = -1.0;
    r.samples = 0;
    r.accel_bias = r.gyro_bias = Eigen::Vector3d::Zero();
    if (r.desc->type == SensorDesc::Type::imu) {
      // The turn-on bias, drawn once per run.
      for (int a = 0; a < 3; ++a) r.accel_bias[a] = r.desc->accel_turn_on_bias * standard_normal(r.rng);
      for (int a = 0; a < 3; ++a) r.gyro_bias[a] = r.desc->gyro_turn_on_bias * standard_normal(r.rng);
    }
  }
}

void SensorSystem::restart(const World& world) {
  (void)world;
  start_streams();
  if (ranges_) {
    ranges_ = std::freopen(ranges_tmp_.c_str(), "wb", ranges_);
    if (!ranges_) throw std::runtime_error("cannot write " + ranges_tmp_);
    std::fputs("t,drone,sensor,range\n", ranges_);
  }
  if (imu_) {
    imu_ = std::freopen(imu_tmp_.c_str(), "wb", imu_);
    if (!imu_) throw std::runtime_error("cannot write " + imu_tmp_);
    std::fputs("t,drone,sensor,ax,ay,az,gx,gy,gz\n", imu_);
  }
  if (!lidar_tmp_.empty()) {
    fs::remove_all(lidar_tmp_);
    fs::create_directories(lidar_tmp_);
  }
}

void SensorSystem::sample(const World& world, bool all) {
  const long tick = world.tick();
  const double hz = world.scene().world.physics_hz;
  for (SensorReading& r : readings_) {
    if (!all && tick < sample_tick(*r.desc, r.samples, hz)) continue;
    const DroneRuntime& d = world.drone(r.drone);
    if (!d.in_world) continue;  // a diverged drone has left the world: its sensors stop
    take(world, r);
  }
}

void SensorSystem::take(const World& world, SensorReading& r) {
  const SensorDesc& s = *r.desc;
  const DroneRuntime& d = world.drone(r.drone);
  const ctrl::State x = d.quad->state();
  const Eigen::Matrix3d R_WB = x.q_WB.toRotationMatrix();
  const Eigen::Matrix3d R_WS = R_WB * s.q_BS.toRotationMatrix();
  const Eigen::Vector3d origin = x.p_W + R_WB * s.position;
  const int self = static_cast<int>(r.drone);
  r.t = world.time();
  ++r.samples;
  buffer_.clear();
  const std::string& drone_name = d.desc->name;

  switch (s.type) {
    case SensorDesc::Type::range: {
      const Eigen::Vector3d dir = R_WB * s.direction;
      const std::optional<RayHit> hit = world.ray_cast(origin + s.min_range * dir, origin + s.max_range * dir, self);
      ++rays_;
      r.hit = hit.has_value();
      r.range = r.hit ? s.min_range + hit->distance : s.max_range;
      if (r.hit && s.noise_std > 0.0) r.range = std::clamp(r.range + s.noise_std * standard_normal(r.rng), 0.0, s.max_range);
      if (ranges_) {
        append_number(buffer_, r.t);
        buffer_ += ',' + drone_name + ',' + s.name + ',';
        append_number(buffer_, r.range);
        buffer_ += '\n';
        std::fwrite(buffer_.data(), 1, buffer_.size(), ranges_);
      }
      break;
    }
    case SensorDesc::Type::lidar: {
      const std::vector<Eigen::Vector3d>& dirs = directions_[static_cast<std::size_t>(&r - readings_.data())];
      r.points.clear();
      r.ranges.resize(dirs.size());
      if (s.horizontal_fov_deg >= 360.0) {
        // A full circle: the bodies in reach sorted into azimuth columns once (World::scan).
        world.scan(origin, R_WS, dirs, s.points_per_channel, s.min_range, s.max_range, self, hits_);
      } else {
        hits_.resize(dirs.size());
        for (std::size_t k = 0; k < dirs.size(); ++k) {
          const Eigen::Vector3d dir_W = R_WS * dirs[k];
          hits_[k] = world.ray_cast(origin + s.min_range * dir_W, origin + s.max_range * dir_W, self);
        }
      }
      for (std::size_t k = 0; k < dirs.size(); ++k) {
        const std::optional<RayHit>& hit = hits_[k];
        double range = s.max_range;
        if (hit) {
          range = s.min_range + hit->distance;
          if (s.noise_std > 0.0) range = std::max(0.0, range + s.noise_std * standard_normal(r.rng));
          const Eigen::Vector3d p = range * dirs[k];
          r.points.insert(r.points.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
        }
        r.ranges[k] = static_cast<float>(range);
      }
      rays_ += static_cast<long long>(dirs.size());
      if (!lidar_tmp_.empty()) write_pcd(r);
      break;
    }
    case SensorDesc::Type::imu: {
      // Specific force at the mount: the centre's acceleration plus the lever arm's
      // (alpha x r + omega x (omega x r)), less gravity, in the sensor's axes.
      const Eigen::Vector3d r_W = R_WB * s.position;
      const Eigen::Vector3d w_W = R_WB * x.w_B;
      const Eigen::Vector3d a_W = world.acceleration(r.drone) + world.angular_acceleration(r.drone).cross(r_W) + w_W.cross(w_W.cross(r_W));
      const Eigen::Vector3d g_W(0.0, 0.0, -world.scene().world.gravity);
      const Eigen::Vector3d f_S = R_WS.transpose() * (a_W - g_W);
      const Eigen::Vector3d w_S = s.q_BS.toRotationMatrix().transpose() * x.w_B;
      // Kalibr / PX4: white noise of density sigma sampled at f has std. dev. sigma sqrt(f); the
      // bias walks by sigma_b sqrt(dt) a sample.
      const double f = s.rate_hz, dt = 1.0 / s.rate_hz;
      for (int a = 0; a < 3; ++a) r.accel_bias[a] += s.accel_random_walk * std::sqrt(dt) * standard_normal(r.rng);
      for (int a = 0; a < 3; ++a) r.gyro_bias[a] += s.gyro_random_walk * std::sqrt(dt) * standard_normal(r.rng);
      for (int a = 0; a < 3; ++a) r.accel[a] = f_S[a] + r.accel_bias[a] + s.accel_noise_density * std::sqrt(f) * standard_normal(r.rng);
      for (int a = 0; a < 3; ++a) r.gyro[a] = w_S[a] + r.gyro_bias[a] + s.gyro_noise_density * std::sqrt(f) * standard_normal(r.rng);
      if (imu_) {
        append_number(buffer_, r.t);
        buffer_ += ',' + drone_name + ',' + s.name;
        for (int a = 0; a < 3; ++a) {
          buffer_ += ',';
          append_number(buffer_, r.accel[a]);
        }
        for (int a = 0; a < 3; ++a) {
          buffer_ += ',';
          append_number(buffer_, r.gyro[a]);
        }
        buffer_ += '\n';
        std::fwrite(buffer_.data(), 1, buffer_.size(), imu_);
      }
      break;
    }
    case SensorDesc::Type::camera:
      break;
  }
}

void SensorSystem::write_pcd(const SensorReading& r) {
  const std::string dir = lidar_tmp_ + "/" + r.label;
  if (r.samples == 1) fs::create_directories(dir);
  char name[32];
  std::snprintf(name, sizeof name, "/%06ld.pcd", r.samples - 1);
  const std::string path = dir + name;
  const std::size_t n = r.points.size() / 3;
  // PCL's PCD v0.7: an unorganised cloud (HEIGHT 1) of float32 x y z, little-endian binary.
  std::string head = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  head += "WIDTH " + std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA binary\n";
  std::FILE* f = open_or_throw(path);
  const bool ok = std::fwrite(head.data(), 1, head.size(), f) == head.size() &&
                  std::fwrite(r.points.data(), sizeof(float), r.points.size(), f) == r.points.size();
  if (std::fclose(f) != 0 || !ok) throw std::runtime_error("cannot write " + path);
}

void SensorSystem::commit() {
  const auto close_and_rename = [](std::FILE*& f, const std::string& tmp) {
    if (!f) return;
    const bool ok = std::fclose(f) == 0;
    f = nullptr;
    const std::string path = tmp.substr(0, tmp.size() - 4);
    if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
      std::remove(tmp.c_str());
      throw std::runtime_error("cannot write " + path);
    }
  };
  close_and_rename(ranges_, ranges_tmp_);
  close_and_rename(imu_, imu_tmp_);
  if (!lidar_tmp_.empty()) {
    const std::string path = out_dir_ + "/lidar";
    fs::remove_all(path);
    fs::rename(lidar_tmp_, path);
    lidar_tmp_.clear();
  }
}

}  // namespace dronesim
