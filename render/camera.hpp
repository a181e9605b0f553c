// Pinhole camera math, apart from OpenGL: view and projection matrices (OpenGL conventions,
// right-handed, looking down -z in eye space) and the ray through a pixel, for clicking a
// target. Pixels: origin at the top left, x right, y down, (0.5, 0.5) the centre of the first.
#pragma once

#include <optional>

#include <Eigen/Dense>

#include "engine/scene.hpp"
#include "engine/snapshot.hpp"

namespace dronesim {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< m, world frame
  Eigen::Vector3d dir = Eigen::Vector3d::UnitX();    ///< unit
};

class Camera {
 public:
  static constexpr double kNear = 0.02;  ///< m
  static constexpr double kFar = 300.0;  ///< m

  Camera() = default;
  Camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, double fov_deg, int width, int height);
  /// An onboard camera: its own up direction (it rolls with the drone) and clip planes.
  Camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up, double fov_deg, int width, int height,
         double near, double far);

  /// The scene's camera (fixed, follow or orbit) at the snapshot's time, for a width x height image.
  static Camera from_scene(const CameraDesc& desc, const Snapshot& snapshot, const Scene& scene, int width, int height);

  Eigen::Matrix4d view() const;
  Eigen::Matrix4d projection() const;
  /// The ray from the eye through pixel (px, py).
  Ray ray(double px, double py) const;
  /// Pixel coordinates of a world point (and whether it is in front of the camera).
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_W) const;

  const Eigen::Vector3d& eye() const { return eye_; }
  const Eigen::Vector3d& target() const { return target_; }
  double fov_deg() const { return fov_deg_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const Eigen::Vector3d& up() const { return up_; }
  double near() const { return near_; }
  double far() const { return far_; }

 private:
  Eigen::Vector3d eye_ = Eigen::Vector3d(-4, -4, 3);
  Eigen::Vector3d target_ = Eigen::Vector3d(0, 0, 1.5);
  double fov_deg_ = 60.0;
  int width_ = 640;
  int height_ = 480;
  Eigen::Vector3d up_ = Eigen::Vector3d::UnitZ();
  double near_ = kNear, far_ = kFar;
};

/// A right-handed view matrix looking from eye at target; `up` must not be parallel to the view
/// direction (if it is, +y stands in).
Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

/// Where a ray meets the horizontal plane z = height, if ahead of its origin.
std::optional<Eigen::Vector3d> intersect_horizontal(const Ray& ray, double height);

}  // namespace dronesim
