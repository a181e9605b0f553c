// Obstacles in the Bullet world: the collision shape for each scene obstacle (boxes, z-axis
// cylinders, spheres, triangle meshes), where an obstacle is at a given time (a trajectory moves
// a kinematic one), and the load-time check that no drone starts inside one.
#pragma once

#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "engine/scene.hpp"

namespace dronesim {

/// A collision shape and what it refers to (a mesh shape keeps its triangles).
struct ObstacleShape {
  std::unique_ptr<btTriangleMesh> triangles;
  std::unique_ptr<btCollisionShape> shape;
};

/// The obstacle's Bullet shape, in its own frame (centred on `position`).
ObstacleShape make_obstacle_shape(const ObstacleDesc& obstacle);

/// Where the obstacle's centre is at time t (its trajectory's point, else `position`).
Eigen::Vector3d obstacle_position(const ObstacleDesc& obstacle, double t);

/// The first drone (in order) whose collision box, at its start, goes more than 5 mm into an
/// obstacle (at time 0), with that obstacle: (drone, obstacle). Resting on one is not inside.
std::optional<std::pair<std::size_t, std::size_t>> first_drone_inside(const std::vector<DroneDesc>& drones,
                                                                      const std::vector<ObstacleDesc>& obstacles);

/// Bullet user indices: a drone's is its index (>= 0), the ground's -1, obstacle k's -2 - k.
inline constexpr int kGroundIndex = -1;
inline int obstacle_user_index(std::size_t k) { return -2 - static_cast<int>(k); }
inline bool is_obstacle_index(int user_index) { return user_index <= -2; }
inline std::size_t obstacle_of_index(int user_index) { return static_cast<std::size_t>(-2 - user_index); }

}  // namespace dronesim
