#include "engine/ray_cast.hpp"

#include <cmath>
#include <limits>

namespace dronesim {
namespace {

using Hit = std::optional<std::pair<double, Eigen::Vector3d>>;

Eigen::Vector3d to_e(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btVector3 to_b(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Collects the nearest hit over the bodies whose boxes the ray passes.
struct Nearest : btBroadphaseRayCallback {
  Eigen::Vector3d from, dir;  // world, dir unit
  double length = 0.0;
  const btCollisionObject* skip = nullptr;
  std::optional<RayHit> best;

  bool process(const btBroadphaseProxy* proxy) override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (obj == skip) return true;
    const btCollisionShape* shape = obj->getCollisionShape();
    const btTransform& T = obj->getWorldTransform();
    const double limit = best ? best->distance : length;
    Hit hit;
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r) R.row(r) = to_e(T.getBasis()[r]).transpose();
    const Eigen::Vector3d o = R.transpose() * (from - to_e(T.getOrigin())), d = R.transpose() * dir;
    switch (shape->getShapeType()) {
      case BOX_SHAPE_PROXYTYPE:
        hit = ray_box(o, d, to_e(static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin()));
        break;
      case CYLINDER_SHAPE_PROXYTYPE: {
        const btVector3 h = static_cast<const btCylinderShape*>(shape)->getHalfExtentsWithMargin();
        if (static_cast<const btCylinderShape*>(shape)->getUpAxis() == 2) {
          hit = ray_cylinder(o, d, h.x(), h.z());
          break;
        }
        [[fallthrough]];
      }
      default: {
        // Meshes (and any other shape): Bullet's own query on this one body.
        btCollisionWorld::ClosestRayResultCallback cb(to_b(from), to_b(from + limit * dir));
        btCollisionWorld::rayTestSingle(btTransform(btQuaternion::getIdentity(), to_b(from)),
                                        btTransform(btQuaternion::getIdentity(), to_b(from + limit * dir)),
                                        const_cast<btCollisionObject*>(obj), shape, T, cb);
        if (cb.hasHit()) hit = std::make_pair(cb.m_closestHitFraction * limit, Eigen::Vector3d(R.transpose() * to_e(cb.m_hitNormalWorld)));
        break;
      }
      case SPHERE_SHAPE_PROXYTYPE:
        hit = ray_sphere(o, d, static_cast<const btSphereShape*>(shape)->getRadius());
        break;
    }
    if (hit && hit->first <= limit) {
      RayHit h;
      h.distance = hit->first;
      h.point = from + hit->first * dir;
      h.normal = (R * hit->second).normalized();
      if (h.normal.dot(dir) > 0.0) h.normal = -h.normal;
      h.user_index = obj->getUserIndex();
      best = h;
    }
    return true;
  }
};

}  // namespace

Hit ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& h) {
  // Slabs: the ray is inside all three between the largest entry and the smallest exit.
  double enter = -std::numeric_limits<double>::infinity(), exit = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (std::abs(o[a]) > h[a]) return std::nullopt;
      continue;
    }
    double t0 = (-h[a] - o[a]) / d[a], t1 = (h[a] - o[a]) / d[a];
    if (t0 > t1) std::swap(t0, t1);
    if (t0 > enter) {
      enter = t0;
      axis = a;
    }
    exit = std::min(exit, t1);
  }
  if (axis < 0 || enter > exit || enter < 0.0) return std::nullopt;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[axis] = d[axis] > 0.0 ? -1.0 : 1.0;
  return std::make_pair(enter, n);
}

Hit ray_cylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r, double hz) {
  Hit best;
  const auto take = [&](double t, const Eigen::Vector3d& n) {
    if (t >= 0.0 && (!best || t < best->first)) best = std::make_pair(t, n);
  };
  // The side: |o_xy + t d_xy| = r, entering (the smaller root), within the height.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double b = o.x() * d.x() + o.y() * d.y(), c = o.x() * o.x() + o.y() * o.y() - r * r;
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      const double t = (-b - std::sqrt(disc)) / a;
      const Eigen::Vector3d p = o + t * d;
      if (std::abs(p.z()) <= hz) take(t, Eigen::Vector3d(p.x(), p.y(), 0.0));
    }
  }
  // The caps, from outside them.
  if (d.z() != 0.0) {
    for (const double z : {hz, -hz}) {
      if ((z > 0.0 && o.z() < z) || (z < 0.0 && o.z() > z)) continue;  // on the inner side of this cap
      const double t = (z - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (p.x() * p.x() + p.y() * p.y() <= r * r) take(t, Eigen::Vector3d(0.0, 0.0, z > 0.0 ? 1.0 : -1.0));
    }
  }
  return best;
}

Hit ray_sphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double r) {
  const double b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = b * b - c;
  if (disc < 0.0 || c < 0.0) return std::nullopt;  // a miss, or from inside
  const double t = -b - std::sqrt(disc);
  if (t < 0.0) return std::nullopt;
  return std::make_pair(t, Eigen::Vector3d(o + t * d));
}

std::optional<RayHit> cast_ray(btCollisionWorld& world, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                               const btCollisionObject* skip) {
  Nearest cb;
  cb.from = from;
  cb.length = (to - from).norm();
  if (!(cb.length > 0.0)) return std::nullopt;
  cb.dir = (to - from) / cb.length;
  cb.skip = skip;
  // What btCollisionWorld::rayTest sets up for the tree's ray-box tests.
  for (int a = 0; a < 3; ++a) {
    cb.m_rayDirectionInverse[a] = cb.dir[a] == 0.0 ? BT_LARGE_FLOAT : 1.0 / cb.dir[a];
    cb.m_signs[a] = cb.m_rayDirectionInverse[a] < 0.0;
  }
  cb.m_lambda_max = cb.length;
  world.getBroadphase()->rayTest(to_b(from), to_b(to), cb);
  return cb.best;
}

}  // namespace dronesim
