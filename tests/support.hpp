// Helpers shared by the tests: paths into the source tree, temporary files, rigid-body RK4.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Dense>

namespace dronesim::test {

inline std::string source_path(const std::string& rel) { return std::string(DRONESIM_SOURCE_ROOT) + "/" + rel; }

/// A fresh directory under the system temp dir, removed when the object dies.
struct TempDir {
  std::filesystem::path path;
  explicit TempDir(const std::string& tag) {
    path = std::filesystem::temp_directory_path() / ("dronesim_" + tag + "_" + std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string str() const { return path.string(); }
};

/// The file's bytes. A file that cannot be opened is a test failure (not ""), so that comparing
/// two files that were never written cannot pass.
inline std::string read_file(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "cannot read " << p;
    return {};
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Rigid-body rotation written independently of the simulator: Euler's equations
/// J w_dot = tau - w x J w and quaternion kinematics q_dot = 1/2 q * (0, w), integrated by RK4.
struct RotationState {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
};

template <class TorqueFn>
RotationState rk4_rotation(RotationState s, const Eigen::Matrix3d& J, TorqueFn torque, double dt, int steps) {
  using Vec7 = Eigen::Matrix<double, 7, 1>;
  const Eigen::Matrix3d J_inv = J.inverse();
  const auto deriv = [&](const Vec7& x) {
    const Eigen::Quaterniond q(x[0], x[1], x[2], x[3]);
    const Eigen::Vector3d w = x.tail<3>();
    const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w.x(), w.y(), w.z());
    Vec7 d;
    d << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z(), J_inv * (torque(q.normalized(), w) - w.cross(J * w));
    return d;
  };
  Vec7 x;
  x << s.q.w(), s.q.x(), s.q.y(), s.q.z(), s.w;
  for (int i = 0; i < steps; ++i) {
    const Vec7 k1 = deriv(x);
    const Vec7 k2 = deriv(x + 0.5 * dt * k1);
    const Vec7 k3 = deriv(x + 0.5 * dt * k2);
    const Vec7 k4 = deriv(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    x.head<4>().normalize();
  }
  s.q = Eigen::Quaterniond(x[0], x[1], x[2], x[3]);
  s.w = x.tail<3>();
  return s;
}

}  // namespace dronesim::test
