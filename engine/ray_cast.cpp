#include "engine/ray_cast.hpp"

#include <cmath>
#include <limits>

namespace dronesim {
namespace {

using Hit = std::optional<std::pair<double, Eigen::Vector3d>>;

Eigen::Vector3d to_e(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btVector3 to_b(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// The ray (from, unit dir) against one body, nearer than `limit`: distance and the surface
/// normal in the world frame.
Hit hit_body(const btCollisionObject& obj, const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double limit) {
  const btCollisionShape* shape = obj.getCollisionShape();
  const btTransform& T = obj.getWorldTransform();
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
                                      const_cast<btCollisionObject*>(&obj), shape, T, cb);
      if (cb.hasHit()) return std::make_pair(cb.m_closestHitFraction * limit, to_e(cb.m_hitNormalWorld));
      return std::nullopt;
    }
    case SPHERE_SHAPE_PROXYTYPE:
      hit = ray_sphere(o, d, static_cast<const btSphereShape*>(shape)->getRadius());
      break;
  }
  if (!hit || hit->first > limit) return std::nullopt;
  return std::make_pair(hit->first, Eigen::Vector3d(R * hit->second));
}

RayHit to_ray_hit(const btCollisionObject& obj, const Eigen::Vector3d& from, const Eigen::Vector3d& dir,
                  const std::pair<double, Eigen::Vector3d>& hit) {
  RayHit h;
  h.distance = hit.first;
  h.point = from + hit.first * dir;
  h.normal = hit.second.normalized();
  if (h.normal.dot(dir) > 0.0) h.normal = -h.normal;
  h.user_index = obj.getUserIndex();
  return h;
}

/// Collects the nearest hit over the bodies whose boxes the ray passes.
struct Nearest : btBroadphaseRayCallback {
  Eigen::Vector3d from, dir;  // world, dir unit
  double length = 0.0;
  const btCollisionObject* skip = nullptr;
  std::optional<RayHit> best;

  bool process(const btBroadphaseProxy* proxy) override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (obj == skip) return true;
    if (const Hit hit = hit_body(*obj, from, dir, best ? best->distance : length)) best = to_ray_hit(*obj, from, dir, *hit);
    return true;
  }
};

/// A body prepared for many rays from one origin: its frame, the origin in it, its shape's numbers.
struct Prepared {
  const btCollisionObject* obj = nullptr;
  enum Kind { box, cylinder, sphere, other } kind = other;
  Eigen::Matrix3d Rt;  // world to body
  Eigen::Vector3d o;   // the scan's origin in the body frame
  Eigen::Vector3d h;   // box half extents; cylinder (r, r, half height)
  double r = 0.0;      // sphere
};

Prepared prepare(const btCollisionObject* obj, const Eigen::Vector3d& origin) {
  Prepared p;
  p.obj = obj;
  const btTransform& T = obj->getWorldTransform();
  for (int r = 0; r < 3; ++r) p.Rt.col(r) = to_e(T.getBasis()[r]);
  p.o = p.Rt * (origin - to_e(T.getOrigin()));
  const btCollisionShape* shape = obj->getCollisionShape();
  switch (shape->getShapeType()) {
    case BOX_SHAPE_PROXYTYPE:
      p.kind = Prepared::box;
      p.h = to_e(static_cast<const btBoxShape*>(shape)->getHalfExtentsWithMargin());
      break;
    case CYLINDER_SHAPE_PROXYTYPE:
      if (static_cast<const btCylinderShape*>(shape)->getUpAxis() == 2) {
        p.kind = Prepared::cylinder;
        p.h = to_e(static_cast<const btCylinderShape*>(shape)->getHalfExtentsWithMargin());
      }
      break;
    case SPHERE_SHAPE_PROXYTYPE:
      p.kind = Prepared::sphere;
      p.r = static_cast<const btSphereShape*>(shape)->getRadius();
      break;
    default:
      break;
  }
  return p;
}

/// The ray from origin + t0 dir (unit, world) against a prepared body; distance from that start.
Hit hit_prepared(const Prepared& p, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t0, double limit) {
  const Eigen::Vector3d d = p.Rt * dir, o = p.o + t0 * d;
  Hit hit;
  switch (p.kind) {
    case Prepared::box:
      hit = ray_box(o, d, p.h);
      break;
    case Prepared::cylinder:
      hit = ray_cylinder(o, d, p.h.x(), p.h.z());
      break;
    case Prepared::sphere:
      hit = ray_sphere(o, d, p.r);
      break;
    case Prepared::other:
      return hit_body(*p.obj, origin + t0 * dir, dir, limit);
  }
  if (!hit || hit->first > limit) return std::nullopt;
  return std::make_pair(hit->first, Eigen::Vector3d(p.Rt.transpose() * hit->second));
}

/// Every body whose box overlaps a query box.
struct Overlapping : btBroadphaseAabbCallback {
  const btCollisionObject* skip = nullptr;
  std::vector<const btCollisionObject*> found;
  bool process(const btBroadphaseProxy* proxy) override {
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (obj != skip) found.push_back(obj);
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

void cast_scan(btCollisionWorld& world, const Eigen::Vector3d& origin, const Eigen::Matrix3d& R_WS,
               const std::vector<Eigen::Vector3d>& dirs, int azimuths, double min_range, double max_range, const btCollisionObject* skip,
               std::vector<std::optional<RayHit>>& out) {
  out.assign(dirs.size(), std::nullopt);
  // The bodies within reach, once for the scan.
  Overlapping near;
  near.skip = skip;
  world.getBroadphase()->aabbTest(to_b(origin - Eigen::Vector3d::Constant(max_range)), to_b(origin + Eigen::Vector3d::Constant(max_range)),
                                  near);
  // Each body into the azimuth columns its box spans, seen from the sensor (its box's corners in
  // the sensor frame, their azimuths about the sensor's z measured from the box centre's): a
  // convex set that leaves the sensor's z axis spans less than half a turn; one that does not
  // (the ground under the sensor, a room around it) is in every column.
  const double step = 2.0 * M_PI / azimuths;
  std::vector<Prepared> bodies;
  bodies.reserve(near.found.size());
  std::vector<std::vector<const Prepared*>> columns(static_cast<std::size_t>(azimuths));
  std::vector<const Prepared*> everywhere;
  for (const btCollisionObject* obj : near.found) bodies.push_back(prepare(obj, origin));
  for (const Prepared& body : bodies) {
    const btCollisionObject* obj = body.obj;
    btVector3 lo, hi;
    obj->getCollisionShape()->getAabb(obj->getWorldTransform(), lo, hi);
    const Eigen::Vector3d l = to_e(lo), h = to_e(hi);
    const Eigen::Vector3d c = R_WS.transpose() * (0.5 * (l + h) - origin);
    const double mid = std::atan2(c.y(), c.x());
    double a0 = 0.0, a1 = 0.0;
    bool around = false;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner((k & 1) ? h.x() : l.x(), (k & 2) ? h.y() : l.y(), (k & 4) ? h.z() : l.z());
      const Eigen::Vector3d q = R_WS.transpose() * (corner - origin);
      if (q.head<2>().norm() < 1e-9) around = true;
      const double d = std::remainder(std::atan2(q.y(), q.x()) - mid, 2.0 * M_PI);
      a0 = std::min(a0, d);
      a1 = std::max(a1, d);
    }
    if (around || a1 - a0 >= M_PI * 0.999) {
      everywhere.push_back(&body);
      continue;
    }
    // Columns j hold the rays at azimuth -pi + j step (lidar_directions); one column of margin each side.
    const auto first = static_cast<long>(std::floor((mid + a0 + M_PI) / step)) - 1;
    const auto last = static_cast<long>(std::ceil((mid + a1 + M_PI) / step)) + 1;
    for (long j = first; j <= last && j - first < azimuths; ++j) {
      columns[static_cast<std::size_t>(((j % azimuths) + azimuths) % azimuths)].push_back(&body);
    }
  }
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const Eigen::Vector3d dir = R_WS * dirs[k];
    double limit = max_range - min_range;
    const Prepared* best = nullptr;
    std::pair<double, Eigen::Vector3d> best_hit;
    const auto test = [&](const Prepared* body) {
      if (const Hit hit = hit_prepared(*body, origin, dir, min_range, limit)) {
        limit = hit->first;
        best = body;
        best_hit = *hit;
      }
    };
    for (const Prepared* body : everywhere) test(body);
    for (const Prepared* body : columns[k % static_cast<std::size_t>(azimuths)]) test(body);
    if (best) out[k] = to_ray_hit(*best->obj, origin + min_range * dir, dir, best_hit);
  }
}

}  // namespace dronesim
