#include "render/camera.hpp"

#include <cmath>

namespace dronesim {

Camera::Camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fov_deg, int width, int height)
    : eye_(eye), target_(target), fov_deg_(fov_deg), width_(width), height_(height) {}

Camera::Camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up, double fov_deg, int width, int height,
               double near, double far)
    : eye_(eye), target_(target), fov_deg_(fov_deg), width_(width), height_(height), up_(up), near_(near), far_(far) {}

Camera Camera::from_scene(const CameraDesc& cam, const Snapshot& snap, const Scene& scene, int width, int height) {
  Eigen::Vector3d eye = cam.position, target = cam.look_at;
  if (cam.mode == "follow" && !snap.drones.empty()) {
    const int i = std::max(0, scene.drone_index(cam.follow));
    const DroneSnapshot& d = snap.drones[static_cast<std::size_t>(i)];
    const Eigen::Vector3d fwd = d.q_WB * Eigen::Vector3d::UnitX();
    Eigen::Vector3d heading(fwd.x(), fwd.y(), 0.0);
    heading = heading.norm() > 1e-6 ? Eigen::Vector3d(heading.normalized()) : Eigen::Vector3d::UnitX();
    target = d.p_W;
    eye = d.p_W - cam.distance * heading + Eigen::Vector3d(0, 0, 0.35 * cam.distance);
  } else if (cam.mode == "orbit") {
    const double a = 2.0 * M_PI * snap.time / cam.orbit_period;
    eye = cam.look_at + cam.distance * Eigen::Vector3d(std::cos(a), std::sin(a), 0.4);
  }
  return Camera(eye, target, cam.fov_deg, width, height);
}

Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-6) s = f.cross(Eigen::Vector3d::UnitY());
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::view() const { return look_at(eye_, target_, up_); }

Eigen::Matrix4d Camera::projection() const {
  const double t = 1.0 / std::tan(fov_deg_ * M_PI / 360.0);
  const double aspect = static_cast<double>(width_) / static_cast<double>(height_);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far_ + near_) / (near_ - far_);
  m(2, 3) = 2 * far_ * near_ / (near_ - far_);
  m(3, 2) = -1;
  return m;
}

Ray Camera::ray(double px, double py) const {
  // Pixel -> normalised device coordinates (y up), then back through the inverse matrices.
  const double x_ndc = 2.0 * px / width_ - 1.0;
  const double y_ndc = 1.0 - 2.0 * py / height_;
  const Eigen::Matrix4d inv = (projection() * view()).inverse();
  const Eigen::Vector4d far = inv * Eigen::Vector4d(x_ndc, y_ndc, 1.0, 1.0);
  const Eigen::Vector3d p_far = far.head<3>() / far.w();
  return {eye_, (p_far - eye_).normalized()};
}

std::optional<Eigen::Vector2d> Camera::project(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector4d clip = projection() * view() * p_W.homogeneous();
  if (clip.w() <= 0.0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * width_, (1.0 - ndc.y()) * 0.5 * height_);
}

std::optional<Eigen::Vector3d> intersect_horizontal(const Ray& ray, double height) {
  if (std::abs(ray.dir.z()) < 1e-12) return std::nullopt;
  const double s = (height - ray.origin.z()) / ray.dir.z();
  if (s <= 0.0) return std::nullopt;
  return ray.origin + s * ray.dir;
}

}  // namespace dronesim
