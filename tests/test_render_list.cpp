// The render list (what a view draws) built without OpenGL: instances per mesh and their level
// of detail, markers, the light and the ground's shadow footprint, the lines.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/camera.hpp"
#include "render/render_list.hpp"

using namespace dronesim;

namespace {

DroneSnapshot drone(const Eigen::Vector3d& p, double arm = 0.25) {
  DroneSnapshot d;
  d.p_W = p;
  d.arm_length = arm;
  d.prop_radius = 0.1;
  d.target = p + Eigen::Vector3d(1, 0, 0);
  d.color = Eigen::Vector3d(0.9, 0.3, 0.2);
  for (int r = 0; r < 4; ++r) d.rotor_positions.col(r) = arm * Eigen::Vector3d(std::cos(r * M_PI / 2), std::sin(r * M_PI / 2), 0);
  return d;
}

Camera camera_at(const Eigen::Vector3d& eye) { return Camera(eye, Eigen::Vector3d(0, 0, 1), 55.0, 640, 480); }

Eigen::Vector3f translation(const Instance& it) { return Eigen::Vector3f(it.model[12], it.model[13], it.model[14]); }

}  // namespace

TEST(RenderList, NearDronesInFullDetailMiddleOnesLowPolyFarOnesAsHubAndArms) {
  // GIVEN drones 2 m, 8 m and 2 km from the camera: a 0.25 m arm spans 0.25 * 461 / d pixels at
  // 480 rows and 55 deg (58, 14 and 0.06 px: full, middle, hub-and-arms)
  Snapshot snap;
  snap.drones = {drone({-3, 0, 1}), drone({3, 0, 1}), drone({1995, 0, 1})};
  const RenderList list = build_render_list(snap, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{});
  // THEN each gets a hub and four arms; the near one the full meshes, the middle one the
  // low-polygon ones, the far one no motors or propellers
  ASSERT_EQ(list.groups[kBody].size(), 1u);
  EXPECT_EQ(list.groups[kBodyLo].size(), 2u);
  EXPECT_EQ(list.groups[kArm].size(), 12u);
  EXPECT_EQ(list.groups[kMotor].size(), 4u);
  EXPECT_EQ(list.groups[kProp].size(), 4u);
  EXPECT_EQ(list.groups[kMotorLo].size(), 4u);
  EXPECT_EQ(list.groups[kPropLo].size(), 4u);
  for (const Instance& m : list.groups[kMotor]) EXPECT_LT((translation(m) - Eigen::Vector3f(-3, 0, 1)).norm(), 0.5f);
  for (const Instance& m : list.groups[kMotorLo]) EXPECT_LT((translation(m) - Eigen::Vector3f(3, 0, 1)).norm(), 0.5f);
  // AND the body sits where the drone is, in its colour
  EXPECT_LT((translation(list.groups[kBody][0]) - Eigen::Vector3f(-3, 0, 1)).norm(), 1e-6f);
  EXPECT_FLOAT_EQ(list.groups[kBody][0].color[0], 0.9f);
}

TEST(RenderList, TheShadowMapGetsTheDetailItsTexelsResolve) {
  // GIVEN a drone 2 m from the camera (full detail in the view), alone (the light's square is
  // about 3.4 m: its 0.25 m arm spans some 150 of 2048 texels), and then with a second drone 600 m
  // off (the square is about 600 m: the arm spans under a texel, the 0.1 m propeller a third)
  Snapshot alone;
  alone.drones = {drone({-3, 0, 1})};
  Snapshot spread = alone;
  spread.drones.push_back(drone({600, 0, 1}));
  const RenderList near = build_render_list(alone, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{});
  const RenderList far = build_render_list(spread, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{});
  // THEN the view draws the near drone in full detail both times
  for (const RenderList* l : {&near, &far}) {
    EXPECT_EQ(l->groups[kBody].size(), 1u);
    EXPECT_EQ(l->groups[kMotor].size(), 4u);
    EXPECT_EQ(l->groups[kProp].size(), 4u);
  }
  // AND alone it casts its full shape, hub, arms, motors and propellers
  EXPECT_EQ(near.shadow_groups[kBody].size(), 1u);
  EXPECT_EQ(near.shadow_groups[kArm].size(), 4u);
  EXPECT_EQ(near.shadow_groups[kMotor].size(), 4u);
  EXPECT_EQ(near.shadow_groups[kProp].size(), 4u);
  // AND in the wide map the low-polygon hub and the arms, no motors or propellers (under the
  // PCF kernel), for both drones
  EXPECT_TRUE(far.shadow_groups[kBody].empty());
  EXPECT_EQ(far.shadow_groups[kBodyLo].size(), 2u);
  EXPECT_EQ(far.shadow_groups[kArm].size(), 8u);
  for (RenderGroup k : {kMotor, kProp, kMotorLo, kPropLo, kStar}) EXPECT_TRUE(far.shadow_groups[k].empty()) << k;
  // WITHOUT shadows nothing is cast
  CameraDesc look;
  look.shadows = false;
  const RenderList none = build_render_list(alone, camera_at({-5, 0, 1}), look, RenderListOptions{});
  for (const auto& group : none.shadow_groups) EXPECT_TRUE(group.empty());
}

TEST(RenderList, TheSkyIsDrawnOnlyAboveWhereTheGroundCoversTheView) {
  // GIVEN the click demo's camera (4 m up, looking down at the drones) over the ground
  Snapshot snap;
  snap.ground = true;
  const Camera camera(Eigen::Vector3d(-4.5, -5.5, 4.0), Eigen::Vector3d(0, 0, 1), 55.0, 870, 800);
  const float from = build_render_list(snap, camera, CameraDesc{}, RenderListOptions{}).sky_from;
  // THEN most of the view is ground
  EXPECT_GT(from, 0.6f);
  EXPECT_LT(from, 0.95f);
  // AND every ray under that row (on a grid, with the view's corners) meets z = 0 inside the
  // ground square, while some ray a few rows above it does not
  const Eigen::Matrix4d inv = (camera.projection() * camera.view()).inverse();
  const auto hits_ground = [&](double x, double y) {  // NDC
    const Eigen::Vector4d n = inv * Eigen::Vector4d(x, y, -1, 1), f = inv * Eigen::Vector4d(x, y, 1, 1);
    const Eigen::Vector3d a = n.head<3>() / n.w(), d = f.head<3>() / f.w() - a;
    if (d.z() >= 0) return false;
    const Eigen::Vector3d p = a + d * (-a.z() / d.z());
    return std::max(std::abs(p.x()), std::abs(p.y())) < kGroundHalf;
  };
  const double top = 2.0 * from - 1.0;
  for (int i = 0; i <= 20; ++i) {
    for (int j = 0; j <= 20; ++j) EXPECT_TRUE(hits_ground(-1.0 + 0.1 * i, -1.0 + (top + 1.0) * j / 20.0)) << i << " " << j;
  }
  bool sky_above = false;
  for (int i = 0; i <= 20; ++i) sky_above = sky_above || !hits_ground(-1.0 + 0.1 * i, top + 2.0 * 4 / 800);
  EXPECT_TRUE(sky_above) << "within four rows of the cut, the sky shows";
  // WITHOUT a ground, or for a rolled camera, the sky is drawn everywhere
  snap.ground = false;
  EXPECT_EQ(build_render_list(snap, camera, CameraDesc{}, RenderListOptions{}).sky_from, 0.0f);
  snap.ground = true;
  const Camera rolled(Eigen::Vector3d(-4.5, -5.5, 4.0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.3, 0, 1).normalized(), 55.0, 870, 800, 0.05, 500.0);
  EXPECT_EQ(build_render_list(snap, rolled, CameraDesc{}, RenderListOptions{}).sky_from, 0.0f);
  // AND (the renderer does not clear the depth under the cut) the ground must really be drawn
  // there: short of the far plane, and not cut off by the near one. A camera 1 cm above the
  // ground (the near plane 2 cm) has no cut; a far plane 20 m off lowers it to where rays meet
  // the ground within 20 m of view depth
  const Camera grazing(Eigen::Vector3d(0, 0, 0.01), Eigen::Vector3d(10, 0, 0.0), 55.0, 870, 800);
  EXPECT_EQ(build_render_list(snap, grazing, CameraDesc{}, RenderListOptions{}).sky_from, 0.0f);
  const Eigen::Vector3d eye(0, -6, 1.5), look(0, 0, 1.2);
  const Camera far_off(eye, look, 55.0, 870, 800), short_sight(eye, look, Eigen::Vector3d::UnitZ(), 55.0, 870, 800, 0.02, 20.0);
  const float full = build_render_list(snap, far_off, CameraDesc{}, RenderListOptions{}).sky_from;
  const float cut = build_render_list(snap, short_sight, CameraDesc{}, RenderListOptions{}).sky_from;
  EXPECT_GT(cut, 0.1f);
  EXPECT_LT(cut, full - 0.01f);
  const Eigen::Matrix4d sinv = (short_sight.projection() * short_sight.view()).inverse();
  for (int i = 0; i <= 20; ++i) {
    const double x = -1.0 + 0.1 * i, y = 2.0 * cut - 1.0;
    const Eigen::Vector4d n = sinv * Eigen::Vector4d(x, y, -1, 1), f = sinv * Eigen::Vector4d(x, y, 1, 1);
    const Eigen::Vector3d a = n.head<3>() / n.w(), d = f.head<3>() / f.w() - a;
    ASSERT_LT(d.z(), 0.0);
    const Eigen::Vector3d p = a + d * (-a.z() / d.z());
    EXPECT_LT((p - eye).dot((look - eye).normalized()), 20.0) << i;
  }
}

TEST(RenderList, MarkersAndLinesFollowTheLook) {
  Snapshot snap;
  snap.drones = {drone({0, 0, 1})};
  snap.drones[0].waypoints = {{2, 0, 1}, {2, 2, 1}};
  snap.drones[0].crashed = true;
  snap.trails = {{Eigen::Vector3f(0, 0, 0.5f), Eigen::Vector3f(0, 0, 1)}};
  snap.wind = Eigen::Vector3d(2, 0, 0);
  CameraDesc look;
  look.trails = true;
  const RenderList on = build_render_list(snap, camera_at({-5, 0, 1}), look, RenderListOptions{});
  // the target and two waypoints get stars; lines: the trail, the waypoint path, the target's
  // drop line to the ground, the crashed drone's cross, the wind arrow
  EXPECT_EQ(on.groups[kStar].size(), 3u);
  ASSERT_EQ(on.lines.size(), 5u);
  EXPECT_TRUE(on.lines[0].strip);
  EXPECT_EQ(on.lines[1].points.size(), 9u);  // target + 2 waypoints
  const std::vector<float>& drop = on.lines[2].points;
  ASSERT_EQ(drop.size(), 6u);
  EXPECT_FLOAT_EQ(drop[2], 1.0f);  // from the target (1, 0, 1) ...
  EXPECT_FLOAT_EQ(drop[3], 1.0f);
  EXPECT_FLOAT_EQ(drop[5], 0.0f);             // ... straight down to the ground
  EXPECT_EQ(on.lines[3].points.size(), 12u);  // the cross: two segments
  EXPECT_FALSE(on.lines[4].strip);            // the arrow: segments
  // a crashed drone is drawn dark (5 m off, its arm 23 px: the middle level of detail)
  ASSERT_EQ(on.groups[kBodyLo].size(), 1u);
  EXPECT_LT(on.groups[kBodyLo][0].color[0], 0.2f);
  look.targets = false;
  look.trails = false;
  look.wind_arrow = false;
  const RenderList off = build_render_list(snap, camera_at({-5, 0, 1}), look, RenderListOptions{});
  EXPECT_TRUE(off.groups[kStar].empty());
  ASSERT_EQ(off.lines.size(), 1u);  // only the crash cross, which does not depend on the look
  snap.drones[0].crashed = false;
  EXPECT_TRUE(build_render_list(snap, camera_at({-5, 0, 1}), look, RenderListOptions{}).lines.empty());
}

TEST(RenderList, ShadowFootprintsHoldEachDronesShadowAndNothingBetween) {
  // GIVEN two drones 3 m up, 6 m apart, over the ground
  Snapshot snap;
  snap.drones = {drone({-3, 0, 3}), drone({3, 0, 3})};
  const RenderList list = build_render_list(snap, camera_at({-8, -8, 5}), CameraDesc{}, RenderListOptions{});
  ASSERT_EQ(list.shadow_footprints.size(), 2u);
  // THEN each drone's shadow centre (down the light direction onto z = 0) lies inside its square,
  // with room for its shape around it
  for (std::size_t i = 0; i < 2; ++i) {
    const Eigen::Vector4f& f = list.shadow_footprints[i];
    const Eigen::Vector3f p = snap.drones[i].p_W.cast<float>();
    const Eigen::Vector2f c = p.head<2>() + list.light_dir.head<2>() * (p.z() / -list.light_dir.z());
    EXPECT_GT(c.x(), f[0] + 0.3f);
    EXPECT_LT(c.x(), f[2] - 0.3f);
    EXPECT_GT(c.y(), f[1] + 0.3f);
    EXPECT_LT(c.y(), f[3] - 0.3f);
    // AND it is a metre or so across, not the ground between them
    EXPECT_LT(f[2] - f[0], 2.0f);
    EXPECT_LT(f[3] - f[1], 2.0f);
  }
  EXPECT_LT(list.shadow_footprints[0][2], list.shadow_footprints[1][0]);
  // WITHOUT shadows there are none
  CameraDesc look;
  look.shadows = false;
  EXPECT_TRUE(build_render_list(snap, camera_at({-8, -8, 5}), look, RenderListOptions{}).shadow_footprints.empty());
}

TEST(RenderList, LabelsForTheWindAndTargetsMarkersForSpecksArrowsForPushes) {
  // GIVEN a near drone (named), a Crazyflie-sized one 40 m off, a push on the first and a wind
  Snapshot snap;
  snap.drones = {drone({0, 0, 1}), drone({40, 0, 1}, 0.046)};
  snap.drones[0].name = "near";
  snap.drones[1].name = "far";
  snap.drones[0].weight = 10.0;
  snap.drones[0].push_W = Eigen::Vector3d(0, 20, 0);  // two weights sideways
  snap.wind = Eigen::Vector3d(0, 1.5, 0);
  const RenderList list = build_render_list(snap, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{});
  // THEN the far drone (under kMarkerPixels on screen: 0.046 m at 45 m is about 0.5 px) is ringed, the near one not
  ASSERT_EQ(list.markers.size(), 1u);
  EXPECT_EQ(list.markers[0].text, "far");
  EXPECT_LT((list.markers[0].at - Eigen::Vector3f(40, 0, 1)).norm(), 1e-5f);
  // AND past kMaxMarkers specks only the selected ones are ringed
  Snapshot swarm;
  for (std::size_t k = 0; k <= kMaxMarkers; ++k) swarm.drones.push_back(drone({40, static_cast<double>(k) - 8.0, 1}, 0.046));
  EXPECT_EQ(build_render_list(swarm, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{}).markers.size(), 0u);
  swarm.drones[3].selected = true;
  const RenderList ringed = build_render_list(swarm, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{});
  ASSERT_EQ(ringed.markers.size(), 1u);
  EXPECT_LT((ringed.markers[0].at - Eigen::Vector3f(40, -5, 1)).norm(), 1e-5f);
  swarm.drones.pop_back();
  EXPECT_EQ(build_render_list(swarm, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{}).markers.size(), kMaxMarkers);
  // AND with two drones (under kLabelAllTargets) both targets are labelled, the wind and the push too
  std::vector<std::string> texts;
  for (const Label& l : list.labels) texts.push_back(l.text);
  EXPECT_NE(std::find(texts.begin(), texts.end(), "near target"), texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "far target"), texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "wind 1.5 m/s"), texts.end());
  EXPECT_NE(std::find(texts.begin(), texts.end(), "push 20 N"), texts.end());
  // AND the push arrow runs from the drone along the force, kPushArrowPerWeight per weight
  const LineBatch& push = list.lines.back();
  ASSERT_EQ(push.points.size(), 18u);  // shaft and a two-line head
  EXPECT_FLOAT_EQ(push.points[0], 0.0f);
  EXPECT_NEAR(push.points[4], 2.0f * kPushArrowPerWeight, 1e-6f);  // the tip's y
  EXPECT_NEAR(push.points[3], 0.0f, 1e-6f);
  // AND past kLabelAllTargets drones only the selected drones' targets are labelled
  Snapshot many;
  for (int i = 0; i < 12; ++i) many.drones.push_back(drone({0, 2.0 * i, 1}));
  for (int i = 0; i < 12; ++i) many.drones[i].name = "d" + std::to_string(i);
  many.drones[5].selected = true;
  const RenderList crowd = build_render_list(many, camera_at({-5, 0, 1}), CameraDesc{}, RenderListOptions{});
  ASSERT_EQ(crowd.labels.size(), 1u);
  EXPECT_EQ(crowd.labels[0].text, "d5 target");
}
