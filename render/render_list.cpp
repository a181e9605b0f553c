#include "render/render_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/sensors.hpp"
#include "engine/world.hpp"

namespace dronesim {
namespace {

using Mat4 = Eigen::Matrix4f;
using Vec3 = Eigen::Vector3f;

Mat4 ortho(float half, float near, float far) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = m(1, 1) = 1.0f / half;
  m(2, 2) = -2.0f / (far - near);
  m(2, 3) = -(far + near) / (far - near);
  return m;
}

Mat4 transform(const Eigen::Matrix3f& R, const Vec3& t, const Vec3& scale) {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = R * scale.asDiagonal();
  m.block<3, 1>(0, 3) = t;
  return m;
}

Instance instance(const Mat4& model, const Vec3& color, float emissive) {
  Instance it{};
  std::copy(model.data(), model.data() + 16, it.model);
  std::copy(color.data(), color.data() + 3, it.color);
  it.emissive = emissive;
  return it;
}

/// A segment from a to b with a two-line head `head` long (independent segments).
LineBatch arrow(const Vec3& a, const Vec3& b, float head, const Vec3& colour) {
  const Vec3 along = (b - a).normalized();
  Vec3 side = along.cross(Vec3::UnitZ());
  if (side.norm() < 1e-3f) side = along.cross(Vec3::UnitX());  // a vertical arrow
  side = 0.5f * head * side.normalized();
  const Vec3 back = b - head * along;
  LineBatch out{false, colour, {}};
  for (const Vec3& p : {a, b, b, Vec3(back + side), b, Vec3(back - side)}) out.points.insert(out.points.end(), {p.x(), p.y(), p.z()});
  return out;
}

}  // namespace

Eigen::Vector3f id_colour(int id) {
  return Eigen::Vector3f(static_cast<float>(id & 0xff), static_cast<float>((id >> 8) & 0xff), static_cast<float>((id >> 16) & 0xff)) /
         255.0f;
}

namespace {

/// A drone's bounding sphere about its centre, m: its arms, and its propellers past them.
double drone_radius(const DroneSnapshot& d) { return 1.5 * d.arm_length + d.prop_radius; }

/// The fraction of the view's height, from the bottom, under which every pixel's ray meets the
/// ground square (so no sky shows there), for a camera without roll above the ground; else 0.
/// Without roll a ray's height component depends on its row only, and rising rows meet the plane
/// farther away; a row is covered when its highest ray, at either side edge (the horizontal
/// length is convex across the row), meets z = 0 inside the square and short of the far plane.
/// The renderer does not clear the depth under it, so the bound must hold: none where the near
/// plane cuts the ground off the bottom of the view.
float sky_from(const Camera& camera) {
  const Eigen::Matrix4d V = camera.view();
  const Eigen::Vector3d right = V.block<1, 3>(0, 0).transpose(), up = V.block<1, 3>(1, 0).transpose(),
                        back = V.block<1, 3>(2, 0).transpose();
  const Eigen::Vector3d eye = camera.eye();
  if (std::abs(right.z()) > 1e-9 || up.z() <= 0.0 || eye.z() <= 0.0) return 0.0f;
  const double ty = std::tan(camera.fov_deg() * M_PI / 360.0), tx = ty * camera.width() / camera.height();
  const double reach = kGroundHalf - std::max(std::abs(eye.x()), std::abs(eye.y())) - 1.0;  // a metre's margin
  const int rows = std::max(1, camera.height());
  // A ray -back + right x + up y meets z = 0 at view depth t = eye_z / -ray_z (its component along
  // the view axis is 1). The lowest rays meet it nearest.
  const double lowest_z = (-back + up * -ty).z();
  if (lowest_z >= 0.0 || eye.z() / -lowest_z <= 1.01 * camera.near()) return 0.0f;
  const auto covered = [&](double y) {  // y in [-1, 1] (NDC), the top of a row
    for (double x : {-tx, tx}) {
      const Eigen::Vector3d ray = -back + right * x + up * (y * ty);
      if (ray.z() >= 0.0) return false;
      const double t = eye.z() / -ray.z();
      if (t * ray.head<2>().norm() > reach || t >= 0.99 * camera.far()) return false;
    }
    return true;
  };
  int row = 0;  // rows from the bottom whose tops are covered
  while (row < rows && covered(2.0 * (row + 1) / rows - 1.0)) ++row;
  return static_cast<float>(row) / static_cast<float>(rows);
}

}  // namespace

RenderList build_render_list(const Snapshot& snap, const Camera& camera, const CameraDesc& look, const RenderListOptions& options) {
  RenderList out;
  const Vec3 eye = out.eye = camera.eye().cast<float>();
  out.view_proj = (camera.projection() * camera.view()).cast<float>();
  if (snap.ground) out.sky_from = sky_from(camera);

  // Light: a sun from above, its orthographic view covering every drone and target.
  Vec3 lo = Vec3::Constant(1e9f), hi = Vec3::Constant(-1e9f);
  for (const DroneSnapshot& d : snap.drones) {
    for (const Eigen::Vector3d& p : {d.p_W, d.target}) {
      lo = lo.cwiseMin(p.cast<float>());
      hi = hi.cwiseMax(p.cast<float>());
    }
  }
  for (const ObstacleSnapshot& o : snap.obstacles) {
    const Vec3 p = o.p_W.cast<float>(), r = Vec3::Constant(static_cast<float>(o.bounding_radius));
    lo = lo.cwiseMin(p - r);
    hi = hi.cwiseMax(p + r);
  }
  lo.z() = std::min(lo.z(), 0.0f);
  const Vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * (hi - lo).norm() + 1.0f;
  const Vec3 light_dir = out.light_dir = Vec3(-0.25f, -0.18f, -1.0f).normalized();
  out.light_radius = radius;
  out.light_vp =
      ortho(radius, 0.1f, 4.0f * radius + 20.0f) *
      look_at((centre - light_dir * (2.0f * radius + 10.0f)).cast<double>(), centre.cast<double>(), Eigen::Vector3d::UnitY()).cast<float>();

  const Eigen::Vector3d forward = (camera.target() - camera.eye()).normalized();
  const double focal_px = 0.5 * options.height / std::tan(camera.fov_deg() * M_PI / 360.0);

  const double shadow_texels_per_m = options.shadow_size / (2.0 * radius);
  auto& groups = out.groups;
  const std::size_t n = snap.drones.size();
  groups[kBody].reserve(n);
  for (int k : {kArm, kMotor, kProp}) groups[k].reserve(4 * n);
  if (look.shadows) out.shadow_groups[kArm].reserve(4 * n);
  const bool seg = options.segmentation;
  // Without shadows a drone outside the view's frustum leaves no trace in it: left out (many
  // small onboard views of a swarm each see a few of its drones). With shadows it may still cast
  // one into the view, so every drone is drawn.
  const Eigen::Matrix4d view = camera.view();
  const double ty = std::tan(camera.fov_deg() * M_PI / 360.0), tx = ty * camera.width() / camera.height();
  const auto outside = [&](const DroneSnapshot& d) {
    if (look.shadows) return false;
    const Eigen::Vector3d c = (view * d.p_W.homogeneous()).head<3>();
    const double z = -c.z(), r = drone_radius(d);
    return z < -r || std::abs(c.x()) > z * tx + r * std::sqrt(1.0 + tx * tx) || std::abs(c.y()) > z * ty + r * std::sqrt(1.0 + ty * ty);
  };
  std::vector<Label> unselected_specks;
  auto& shadow_groups = out.shadow_groups;
  for (const DroneSnapshot& d : snap.drones) {
    if (static_cast<int>(&d - snap.drones.data()) == options.skip_drone || outside(d)) continue;
    // In a segmentation view every part is its drone's id, unlit.
    const auto part = [&](const Mat4& m, const Vec3& c, float emissive) {
      return seg ? instance(m, id_colour(d.id), 1.0f) : instance(m, c, emissive);
    };
    const Eigen::Matrix3f R = d.q_WB.toRotationMatrix().cast<float>();
    const Vec3 p = d.p_W.cast<float>();
    const float L = static_cast<float>(d.arm_length);
    // A crashed drone is drawn dark, so it stands out in a swarm.
    const Vec3 color = d.crashed ? Vec3(0.15f, 0.15f, 0.15f) : Vec3(d.color.cast<float>());
    // Level of detail: a drone whose arm spans under kDetailPixels on screen is drawn as hub
    // and arms only (its motors and propellers would be sub-pixel); swarms stay cheap to watch.
    const double depth = std::max(Camera::kNear, (d.p_W - camera.eye()).dot(forward));
    const double arm_px = d.arm_length * focal_px / depth;
    const bool detailed = arm_px >= kDetailPixels, mid = arm_px < kMidDetailPixels;
    // The same in the shadow map, by its texels: a propeller spanning less than the PCF kernel
    // (3 texels) leaves no shape in the shadow, so its motors and propellers are left out; an arm
    // under kMidDetailPixels texels casts the low-polygon meshes' shadow (the same outline).
    const bool casts = look.shadows;
    const bool shadow_detailed = d.prop_radius * shadow_texels_per_m >= kShadowDetailTexels;
    // (What is small on screen casts a shadow small on screen: the view's detail bounds the shadow's.)
    const bool shadow_mid = mid || d.arm_length * shadow_texels_per_m < kMidDetailPixels;
    const bool own_meshes = d.visuals && !d.visuals->empty();
    if (own_meshes) {
      // The model's own meshes (a URDF's visuals) in place of the hub, arms and propellers.
      const Mat4 body = transform(R, p, Vec3::Ones());
      for (const DroneVisual& v : *d.visuals) {
        const Mat4 m = body * v.pose.matrix().cast<float>() * Vec3(v.scale.cast<float>()).homogeneous().asDiagonal();
        out.meshes.push_back({v.mesh, part(m, v.coloured && !d.crashed ? Vec3(v.colour.cast<float>()) : color, 0.0f)});
      }
    } else {
      const Instance body = part(transform(R, p, Vec3::Constant(L)), color, 0.0f);
      groups[mid ? kBodyLo : kBody].push_back(body);
      if (casts) shadow_groups[shadow_mid ? kBodyLo : kBody].push_back(body);
    }
    // Markers go by the view's own pixels (options.height may be a scaled-down render target's).
    if (options.overlays && arm_px * camera.height() / options.height < kMarkerPixels) {
      (d.selected ? out.markers : unselected_specks).push_back({p, color, d.name});
    }
    for (int r = 0; r < 4 && !own_meshes; ++r) {
      const Vec3 rp = d.rotor_positions.col(r).cast<float>();
      const float yaw = std::atan2(rp.y(), rp.x());
      const float len = rp.head<2>().norm();
      const Eigen::Matrix3f Rz = Eigen::AngleAxisf(yaw, Vec3::UnitZ()).toRotationMatrix();
      const Instance arm = part(transform(R * Rz, p, Vec3(len, L, L)), Vec3(0.18f, 0.18f, 0.2f), 0.0f);
      groups[kArm].push_back(arm);
      if (casts) shadow_groups[kArm].push_back(arm);
      const bool in_view = detailed, in_shadow = casts && shadow_detailed && detailed;
      if (!in_view && !in_shadow) continue;
      const Vec3 pod = p + R * rp;
      const Instance motor = part(transform(R, pod, Vec3::Constant(L)), Vec3(0.55f, 0.56f, 0.6f), 0.0f);
      const float angle = static_cast<float>(std::fmod(d.rotor_angles[r], 2.0 * M_PI));
      const Eigen::Matrix3f Rp = R * Eigen::AngleAxisf(angle, Vec3::UnitZ()).toRotationMatrix();
      const float pr = static_cast<float>(d.prop_radius);
      const Vec3 prop_colour = d.spins[r] > 0 ? Vec3(0.08f, 0.08f, 0.1f) : Vec3(0.85f, 0.85f, 0.88f);
      const Instance prop = part(transform(Rp, pod + R * Vec3(0, 0, 0.1f * L), Vec3(pr, pr, pr)), prop_colour, 0.0f);
      if (in_view) {
        groups[mid ? kMotorLo : kMotor].push_back(motor);
        groups[mid ? kPropLo : kProp].push_back(prop);
      }
      if (in_shadow) {
        shadow_groups[shadow_mid ? kMotorLo : kMotor].push_back(motor);
        shadow_groups[shadow_mid ? kPropLo : kProp].push_back(prop);
      }
    }
    if (look.targets && !seg) {
      // The star stands upright and turns to face the camera; waypoints get smaller ones.
      const float size = std::max(0.06f, 0.45f * L);
      const auto star = [&](const Eigen::Vector3d& at, float scale, const Vec3& c) {
        const Vec3 tp = at.cast<float>();
        const float face = std::atan2(eye.y() - tp.y(), eye.x() - tp.x()) + static_cast<float>(M_PI / 2);
        groups[kStar].push_back(
            instance(transform(Eigen::AngleAxisf(face, Vec3::UnitZ()).toRotationMatrix(), tp, Vec3::Constant(scale * size)), c, 0.55f));
      };
      star(d.target, d.selected ? 1.3f : 1.0f, d.selected ? Vec3(1.0f, 0.85f, 0.1f) : Vec3(1.0f, 0.55f, 0.05f));
      if (n <= kLabelAllTargets || d.selected) {
        out.labels.push_back({d.target.cast<float>() + Vec3(0.0f, 0.0f, 1.2f * size), Vec3(1.0f, 0.85f, 0.4f), d.name + " target"});
      }
      for (const Eigen::Vector3d& w : d.waypoints) star(w, 0.6f, Vec3(1.0f, 0.7f, 0.3f));
    }
  }
  // Rings for every speck while there are few; past kMaxMarkers only the selected ones keep theirs
  // (a hundred rings hid the swarm they were meant to show).
  if (out.markers.size() + unselected_specks.size() <= kMaxMarkers) {
    out.markers.insert(out.markers.end(), unselected_specks.begin(), unselected_specks.end());
  }

  for (const ObstacleSnapshot& o : snap.obstacles) {
    const Mat4 m = transform(o.q_WO.toRotationMatrix().cast<float>(), o.p_W.cast<float>(), o.scale.cast<float>());
    const Instance it = seg ? instance(m, id_colour(o.id), 1.0f) : instance(m, o.color.cast<float>(), 0.0f);
    const auto add = [&](RenderGroup k) {
      groups[k].push_back(it);
      if (look.shadows) shadow_groups[k].push_back(it);
    };
    switch (o.shape) {
      case ObstacleSnapshot::Shape::box:
        add(kObstacleBox);
        break;
      case ObstacleSnapshot::Shape::cylinder:
        add(kObstacleCylinder);
        break;
      case ObstacleSnapshot::Shape::sphere:
        add(kObstacleSphere);
        break;
      case ObstacleSnapshot::Shape::mesh:
        out.meshes.push_back({o.mesh, it});
        break;
    }
  }

  out.ground = snap.ground;
  out.shadows = look.shadows;
  if (seg) {
    // The ground as a flat slab of id 1 (its top at z = 0), no sky, no shadows, no lines.
    if (snap.ground) {
      groups[kObstacleBox].push_back(
          instance(transform(Eigen::Matrix3f::Identity(), Vec3(0, 0, -0.5f), Vec3(2.0f * kGroundHalf, 2.0f * kGroundHalf, 1.0f)),
                   id_colour(1), 1.0f));
    }
    out.ground = false;
    out.shadows = false;
    out.sky = false;
    out.clear_colour = Vec3::Zero();
    return out;
  }
  if (snap.ground && look.shadows && (n > 0 || !snap.obstacles.empty())) {
    // The casters' shadow footprints on z = 0: each drone's bounding sphere carried down the
    // light direction, widened by the ellipse's stretch 1 / |l_z| and by the PCF kernel's reach
    // (two shadow-map texels) plus a margin; the same for each obstacle. Outside them the shadow
    // map holds only the cleared depth, so the lookup would return 1 exactly: the cheap variant
    // draws the same pixels. One square each, not their bounding rectangle: a spread-out swarm's
    // rectangle is mostly ground no shadow falls on.
    const float reach = 3.0f * 2.0f * radius / static_cast<float>(options.shadow_size) + 0.05f;
    const float edge = kGroundHalf - 1e-3f;
    const auto square = [&](const Eigen::Vector2f& c, float r) {
      const Eigen::Vector2f lo2 = (c.array() - r).cwiseMax(-edge).cwiseMin(edge), hi2 = (c.array() + r).cwiseMax(-edge).cwiseMin(edge);
      if (hi2.x() > lo2.x() && hi2.y() > lo2.y()) out.shadow_footprints.emplace_back(lo2.x(), lo2.y(), hi2.x(), hi2.y());
    };
    out.shadow_footprints.reserve(n + snap.obstacles.size());
    for (const DroneSnapshot& d : snap.drones) {
      const Vec3 p = d.p_W.cast<float>();
      const float r = static_cast<float>(drone_radius(d)) / std::abs(light_dir.z()) + reach;
      square(p.head<2>() + light_dir.head<2>() * (p.z() / -light_dir.z()), r);
    }
    for (const ObstacleSnapshot& o : snap.obstacles) {
      const Vec3 p = o.p_W.cast<float>();
      const float r = static_cast<float>(o.bounding_radius) / std::abs(light_dir.z()) + reach;
      square(p.head<2>() + light_dir.head<2>() * (std::max(0.0f, p.z()) / -light_dir.z()), r);
    }
  }

  if (out.shadows) {
    // The parts of the shadow map the passes read (RenderList::shadow_parts), and their bounding
    // region. The light's view is orthographic, so a sphere of radius r is a disc of
    // r / light_radius in its coordinates. The 3x3 PCF kernel of bilinear taps reads two texels
    // past its centre; one more for rounding.
    const float margin = 3.0f * 2.0f / static_cast<float>(options.shadow_size);
    Eigen::Vector2f lo2 = Eigen::Vector2f::Constant(1e9f), hi2 = Eigen::Vector2f::Constant(-1e9f);
    out.shadow_parts.reserve(2 * n + 2 * snap.obstacles.size() + groups[kStar].size());
    const auto part = [&](const Eigen::Vector2f& a, const Eigen::Vector2f& b) {
      const Eigen::Vector4f r(std::max(-1.0f, a.x() - margin), std::max(-1.0f, a.y() - margin), std::min(1.0f, b.x() + margin),
                              std::min(1.0f, b.y() + margin));
      if (r[2] <= r[0] || r[3] <= r[1]) return;  // off the map
      out.shadow_parts.push_back(r);
      lo2 = lo2.cwiseMin(r.head<2>());
      hi2 = hi2.cwiseMax(r.tail<2>());
    };
    const auto light_xy = [&](const Vec3& p) { return Eigen::Vector2f((out.light_vp * p.homogeneous()).head<2>()); };
    const auto cover = [&](const Vec3& p, float r) {
      const Eigen::Vector2f q = light_xy(p);
      const float rr = r / out.light_radius;
      part(q.array() - rr, q.array() + rr);
    };
    for (const DroneSnapshot& d : snap.drones) {
      // (A model's own meshes may reach past the arms: twice the sphere.)
      const bool own = d.visuals && !d.visuals->empty();
      cover(d.p_W.cast<float>(), static_cast<float>((own ? 2.0 : 1.0) * drone_radius(d)));
    }
    for (const ObstacleSnapshot& o : snap.obstacles) cover(o.p_W.cast<float>(), static_cast<float>(o.bounding_radius));
    for (const Eigen::Vector4f& f : out.shadow_footprints) {
      Eigen::Vector2f a = Eigen::Vector2f::Constant(1e9f), b = Eigen::Vector2f::Constant(-1e9f);
      for (const Vec3& c : {Vec3(f[0], f[1], 0), Vec3(f[2], f[1], 0), Vec3(f[0], f[3], 0), Vec3(f[2], f[3], 0)}) {
        const Eigen::Vector2f q = light_xy(c);
        a = a.cwiseMin(q);
        b = b.cwiseMax(q);
      }
      part(a, b);
    }
    for (const Instance& star : groups[kStar]) {
      const Mat4 m = Eigen::Map<const Mat4>(star.model);
      cover(m.block<3, 1>(0, 3), m.block<3, 1>(0, 0).norm() + m.block<3, 1>(0, 1).norm() + m.block<3, 1>(0, 2).norm());
    }
    if (hi2.x() >= lo2.x()) out.shadow_region << lo2, hi2;
  }

  if (look.trails) {
    for (std::size_t i = 0; i < snap.trails.size() && i < n; ++i) {
      if (snap.trails[i].size() < 2) continue;
      std::vector<float> pts;
      for (const Vec3& p : snap.trails[i]) pts.insert(pts.end(), {p.x(), p.y(), p.z()});
      out.lines.push_back({true, snap.drones[i].color.cast<float>() * 0.8f, std::move(pts)});
    }
  }
  if (look.targets) {
    for (const DroneSnapshot& d : snap.drones) {
      if (d.waypoints.empty()) continue;
      std::vector<float> pts{static_cast<float>(d.target.x()), static_cast<float>(d.target.y()), static_cast<float>(d.target.z())};
      for (const Eigen::Vector3d& w : d.waypoints) {
        pts.insert(pts.end(), {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())});
      }
      out.lines.push_back({true, Vec3(1.0f, 0.6f, 0.2f), std::move(pts)});
    }
    if (snap.ground) {
      // A drop line from each target to the ground under it: where in depth the star floats.
      LineBatch drops{false, Vec3(0.75f, 0.5f, 0.2f), {}};
      for (const DroneSnapshot& d : snap.drones) {
        const Vec3 t = d.target.cast<float>();
        if (t.z() > 0.0f) drops.points.insert(drops.points.end(), {t.x(), t.y(), t.z(), t.x(), t.y(), 0.0f});
      }
      if (!drops.points.empty()) out.lines.push_back(std::move(drops));
    }
  }
  if (!options.overlays) return out;
  // A crashed drone gets a red cross over it, so a crash in a swarm is seen, not only listed.
  LineBatch crosses{false, Vec3(0.9f, 0.1f, 0.1f), {}};
  for (const DroneSnapshot& d : snap.drones) {
    if (!d.crashed) continue;
    const Vec3 c = d.p_W.cast<float>() + Vec3(0.0f, 0.0f, 0.02f);
    const float a = 1.5f * static_cast<float>(d.arm_length);
    crosses.points.insert(crosses.points.end(), {c.x() - a, c.y() - a, c.z(), c.x() + a, c.y() + a, c.z(), c.x() - a, c.y() + a, c.z(),
                                                 c.x() + a, c.y() - a, c.z()});
  }
  if (!crosses.points.empty()) out.lines.push_back(std::move(crosses));
  const Vec3 wind = snap.wind.cast<float>();
  if (look.wind_arrow && wind.norm() > 1e-3f) {
    // From the look-at point, 0.3 m per m/s.
    const Vec3 a = camera.target().cast<float>() + Vec3(0, 0, 0.8f), b = a + 0.3f * wind;
    out.lines.push_back(arrow(a, b, 0.2f, Vec3(0.1f, 0.3f, 0.8f)));
    char text[48];
    std::snprintf(text, sizeof text, "wind %.2g m/s", static_cast<double>(wind.norm()));
    out.labels.push_back({b, Vec3(0.55f, 0.7f, 1.0f), text});
  }
  // A push acting on a drone: an orange arrow along the force, its length in the drone's weights.
  for (const DroneSnapshot& d : snap.drones) {
    const Vec3 f = d.push_W.cast<float>();
    if (!(f.norm() > 1e-9f)) continue;
    const float weights = std::min(4.0f, f.norm() / static_cast<float>(std::max(1e-9, d.weight)));
    const Vec3 a = d.p_W.cast<float>(), b = a + std::max(0.05f, kPushArrowPerWeight * weights) * f.normalized();
    out.lines.push_back(arrow(a, b, 0.3f * (b - a).norm(), Vec3(1.0f, 0.5f, 0.1f)));
    char text[64];
    std::snprintf(text, sizeof text, "push %.2g N", static_cast<double>(f.norm()));
    out.labels.push_back({b, Vec3(1.0f, 0.6f, 0.2f), text});
  }
  return out;
}

void add_sensor_lines(RenderList& list, const World& world, const SensorSystem& sensors, const std::vector<char>& selected) {
  LineBatch hits{false, Vec3(0.1f, 0.85f, 0.3f), {}}, misses{false, Vec3(0.55f, 0.55f, 0.55f), {}};
  LineBatch points{false, Vec3(0.95f, 0.2f, 0.75f), {}};
  const auto put = [](LineBatch& b, const Eigen::Vector3d& p) {
    b.points.insert(b.points.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  };
  for (const SensorReading& r : sensors.readings()) {
    if (r.drone >= selected.size() || !selected[r.drone] || r.t < 0.0) continue;
    const ctrl::State x = world.drone(r.drone).quad->state();
    const Eigen::Matrix3d R_WB = x.q_WB.toRotationMatrix();
    const Eigen::Vector3d mount = x.p_W + R_WB * r.desc->position;
    if (r.desc->type == SensorDesc::Type::range) {
      LineBatch& b = r.hit ? hits : misses;
      put(b, mount);
      put(b, mount + r.range * (R_WB * r.desc->direction));
    } else if (r.desc->type == SensorDesc::Type::lidar) {
      // A cross 3 cm across at each point, in the world (the scan drawn where the drone is now).
      const Eigen::Matrix3d R_WS = R_WB * r.desc->q_BS.toRotationMatrix();
      for (std::size_t k = 0; k + 2 < r.points.size(); k += 3) {
        const Eigen::Vector3d p = mount + R_WS * Eigen::Vector3d(r.points[k], r.points[k + 1], r.points[k + 2]);
        for (int a = 0; a < 3; a += 2) {
          Eigen::Vector3d d = Eigen::Vector3d::Zero();
          d[a] = 0.015;
          put(points, p - d);
          put(points, p + d);
        }
      }
    }
  }
  for (LineBatch* b : {&hits, &misses, &points}) {
    if (!b->points.empty()) list.lines.push_back(std::move(*b));
  }
}

}  // namespace dronesim
