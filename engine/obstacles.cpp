#include "engine/obstacles.hpp"

#include <algorithm>

#include "drones/quadrotor.hpp"

namespace dronesim {

double ObstacleDesc::bounding_radius() const {
  switch (shape) {
    case Shape::box:
      return 0.5 * size.norm();
    case Shape::cylinder:
      return std::hypot(radius, 0.5 * height);
    case Shape::sphere:
      return radius;
    case Shape::mesh: {
      double r = 0.0;
      for (std::size_t i = 0; i + 2 < mesh->vertices.size(); i += 3) {
        r = std::max(r, Eigen::Vector3d(mesh->vertices[i], mesh->vertices[i + 1], mesh->vertices[i + 2]).norm());
      }
      return r;
    }
  }
  return 0.0;
}

ObstacleShape make_obstacle_shape(const ObstacleDesc& o) {
  ObstacleShape out;
  switch (o.shape) {
    case ObstacleDesc::Shape::box:
      out.shape = std::make_unique<btBoxShape>(to_bt(0.5 * o.size));
      break;
    case ObstacleDesc::Shape::cylinder:
      out.shape = std::make_unique<btCylinderShapeZ>(btVector3(o.radius, o.radius, 0.5 * o.height));
      break;
    case ObstacleDesc::Shape::sphere:
      out.shape = std::make_unique<btSphereShape>(o.radius);
      break;
    case ObstacleDesc::Shape::mesh: {
      out.triangles = std::make_unique<btTriangleMesh>();
      const std::vector<float>& v = o.mesh->vertices;
      for (std::size_t i = 0; i + 8 < v.size(); i += 9) {
        out.triangles->addTriangle(btVector3(v[i], v[i + 1], v[i + 2]), btVector3(v[i + 3], v[i + 4], v[i + 5]),
                                   btVector3(v[i + 6], v[i + 7], v[i + 8]));
      }
      out.shape = std::make_unique<btBvhTriangleMeshShape>(out.triangles.get(), true);
      break;
    }
  }
  // Bullet's default 4 cm margin would round a box's edges and stop rays short of its faces.
  if (o.shape != ObstacleDesc::Shape::sphere) out.shape->setMargin(0.001);
  return out;
}

Eigen::Vector3d obstacle_position(const ObstacleDesc& o, double t) {
  if (!o.trajectory) return o.position;
  const TrajectoryDesc& tr = *o.trajectory;
  return ctrl::TimedTrajectory::at(*tr.shape, tr.start, tr.loop, tr.ramp, t).p;
}

namespace {

/// Counts penetrations deeper than kInside between the tested drone and any obstacle.
struct InsideCallback : btCollisionWorld::ContactResultCallback {
  static constexpr double kInside = 0.005;  // m
  int obstacle = -1;
  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* a, int, int, const btCollisionObjectWrapper* b, int,
                           int) override {
    if (cp.getDistance() < -kInside && obstacle < 0) {
      const int ia = a->getCollisionObject()->getUserIndex(), ib = b->getCollisionObject()->getUserIndex();
      obstacle = static_cast<int>(obstacle_of_index(is_obstacle_index(ia) ? ia : ib));
    }
    return 0;
  }
};

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> first_drone_inside(const std::vector<DroneDesc>& drones,
                                                                      const std::vector<ObstacleDesc>& obstacles) {
  if (obstacles.empty()) return std::nullopt;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btCollisionWorld world(&dispatcher, &broadphase, &config);
  std::vector<ObstacleShape> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    shapes.push_back(make_obstacle_shape(obstacles[k]));
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shapes.back().shape.get());
    obj->setWorldTransform(btTransform(to_bt(obstacles[k].q_WO), to_bt(obstacle_position(obstacles[k], 0.0))));
    obj->setUserIndex(obstacle_user_index(k));
    world.addCollisionObject(obj.get());
    objects.push_back(std::move(obj));
  }
  std::vector<std::pair<const QuadrotorModel*, std::unique_ptr<btBoxShape>>> boxes;
  for (std::size_t i = 0; i < drones.size(); ++i) {
    const DroneDesc& d = drones[i];
    auto it = std::find_if(boxes.begin(), boxes.end(), [&](const auto& b) { return b.first == d.model.get(); });
    if (it == boxes.end()) {
      boxes.emplace_back(d.model.get(), std::make_unique<btBoxShape>(to_bt(d.model->collision_half_extents)));
      boxes.back().second->setMargin(0.0);
      it = boxes.end() - 1;
    }
    btCollisionObject drone;
    drone.setCollisionShape(it->second.get());
    drone.setWorldTransform(btTransform(to_bt(d.init.q_WB), to_bt(d.init.p_W)));
    drone.setUserIndex(static_cast<int>(i));
    InsideCallback hit;
    world.contactTest(&drone, hit);
    if (hit.obstacle >= 0) return std::make_pair(i, static_cast<std::size_t>(hit.obstacle));
  }
  return std::nullopt;
}

}  // namespace dronesim
