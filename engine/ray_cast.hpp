// Ray casts for the sensors and the window's picking: Bullet's broadphase (its dynamic AABB tree)
// finds the bodies a ray's box passes, and the hit on each is solved in closed form for boxes,
// z-axis cylinders and spheres (the drones, the ground slab and the primitive obstacles), and by
// Bullet's own triangle-BVH query for meshes. Bullet's general rayTest sweeps every convex shape
// by GJK (btSubsimplexConvexCast), which costs about 1 us a ray here; the closed forms, about a
// tenth of that (bench: BM_LidarScan).
#pragma once

#include <optional>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <Eigen/Dense>

namespace dronesim {

/// What a ray met.
struct RayHit {
  double distance = 0.0;                              ///< m from the ray's origin
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    ///< world, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< the surface's, world, unit, facing the ray's origin
  int user_index = -1;                                ///< the body's user index (a drone's index, the ground's -1, ...)
};

/// The nearest body of `world` on the segment from -> to, skipping `skip` (may be null).
std::optional<RayHit> cast_ray(btCollisionWorld& world, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                               const btCollisionObject* skip);

/// A lidar scan: the rays R_WS dirs[k] from `origin`, between min_range and max_range, dirs in
/// lidar_directions' order for a full circle of `azimuths` columns (ray k in column k % azimuths).
/// The bodies in reach are found once and put into the azimuth columns they span, so each ray
/// tests only those (and the few around the sensor: the ground below it, walls around it).
/// out[k]: ray k's hit (distance from its start at min_range), or nullopt.
void cast_scan(btCollisionWorld& world, const Eigen::Vector3d& origin, const Eigen::Matrix3d& R_WS,
               const std::vector<Eigen::Vector3d>& dirs, int azimuths, double min_range, double max_range, const btCollisionObject* skip,
               std::vector<std::optional<RayHit>>& out);

/// Entry distance t >= 0 along the unit direction d from o into the axis-aligned box |x| <= h
/// (local frame), with the face normal; nullopt when the ray misses it or starts inside.
std::optional<std::pair<double, Eigen::Vector3d>> ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h);
/// The same for the cylinder x^2 + y^2 <= r^2, |z| <= hz, and the sphere |x| <= r.
std::optional<std::pair<double, Eigen::Vector3d>> ray_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hz);
std::optional<std::pair<double, Eigen::Vector3d>> ray_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r);

}  // namespace dronesim
