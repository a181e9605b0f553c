// Rendering and image regression: goldens rendered for real through EGL (Mesa llvmpipe on CI;
// no GL context is a failure, never a skip), the comparator's own behaviour, determinism, and
// capture leaving the simulation untouched.
//
// Refresh goldens on purpose: DRONESIM_UPDATE_GOLDENS=1 ctest --test-dir build -R Golden
// (or `cmake --build build --target update-goldens`), then look at tests/golden/*.png.
#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include <epoxy/gl.h>

#include "render/capture.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"
#include "engine/mesh.hpp"
#include "engine/runner.hpp"
#include "engine/world.hpp"
#include "golden.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

/// One GL context and renderer for the whole test program.
struct Gl {
  HeadlessGl context;
  Renderer renderer{RenderOptions{400, 300}, default_mesh_dir()};
};
Gl& gl() {
  static Gl instance;
  return instance;
}

/// Flies a scene for its duration and renders its last instant.
Image render_scene(Scene s, const std::function<void(World&)>& before = {}) {
  World w(s, 0);
  if (before) before(w);
  const long ticks = std::lround(s.duration * s.world.physics_hz);
  for (long k = 0; k < ticks; ++k) w.step();
  return gl().renderer.render(w, s.camera);
}

Scene golden_scene(const std::string& name) { return load_scene(test::source_path("tests/scenes/render_" + name + ".yaml")); }

}  // namespace

TEST(Render, HeadlessContextIsOpenGl33) {
  const std::string d = gl().context.describe();
  std::printf("%s\n", d.c_str());
  EXPECT_FALSE(gl().context.platform().empty());
  // The context's own version, asked of GL: at least 3.3, a core profile.
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 33) << d;
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT) << d;
}

TEST(Golden, SingleDroneHoveringSideView) { test::expect_matches_golden("hover_side", render_scene(golden_scene("hover_side"))); }
TEST(Golden, TiltedDroneInFlight) { test::expect_matches_golden("tilted_flight", render_scene(golden_scene("tilted_flight"))); }
TEST(Golden, SwarmOfNineFromAbove) { test::expect_matches_golden("swarm_top", render_scene(golden_scene("swarm_top"))); }
TEST(Golden, ObstaclesOfEveryShapeWithTheirShadows) {
  test::expect_matches_golden("obstacles", render_scene(golden_scene("obstacles")));
}
TEST(Golden, CloseUpPropellersAndTargetStar) { test::expect_matches_golden("closeup", render_scene(golden_scene("closeup"))); }

TEST(Render, SameSceneSameTimeGivesByteIdenticalPng) {
  const std::string a = test::kOutDir + "/determinism_a.png", b = test::kOutDir + "/determinism_b.png";
  std::filesystem::create_directories(test::kOutDir);
  write_png(a, render_scene(golden_scene("swarm_top")));
  write_png(b, render_scene(golden_scene("swarm_top")));
  const std::string da = test::read_file(a);
  EXPECT_GT(da.size(), 1000u);
  EXPECT_EQ(da, test::read_file(b));
}

TEST(Render, TheDroneIsReallyDrawnInItsColour) {
  // The hover scene's drone is red-orange (0.9, 0.3, 0.2): some pixels must be strongly red,
  // and none of the background is.
  const Image img = render_scene(golden_scene("hover_side"));
  int red = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.at(x, y);
      red += (p[0] > 120 && p[0] > 2 * p[1] && p[0] > 2 * p[2]) ? 1 : 0;
    }
  }
  EXPECT_GT(red, 50);
}

TEST(Render, TheDepthLeftUnderTheGroundNeverReachesTheImage) {
  // GIVEN a renderer that has drawn drones right in front of its camera (its depth buffer near
  // everywhere they were), and one that has drawn nothing yet
  Snapshot near_drones;
  near_drones.ground = true;
  for (int i = 0; i < 6; ++i) {
    DroneSnapshot d;
    d.p_W = Eigen::Vector3d(-2.6 + 0.25 * i, -3.4 + 0.1 * i, 2.2 + 0.15 * i);
    d.target = d.p_W;
    d.arm_length = 0.2;
    d.prop_radius = 0.08;
    d.color = Eigen::Vector3d(0.9, 0.3, 0.2);
    for (int r = 0; r < 4; ++r) d.rotor_positions.col(r) = 0.2 * Eigen::Vector3d(std::cos(r * M_PI / 2 + M_PI / 4), std::sin(r * M_PI / 2 + M_PI / 4), 0);
    near_drones.drones.push_back(d);
  }
  const Camera close_by(Eigen::Vector3d(-3, -4, 3), Eigen::Vector3d(0, 0, 1), 55.0, 400, 300);
  gl();  // the program's context
  Renderer used{RenderOptions{400, 300}, default_mesh_dir()};
  used.render(near_drones, close_by, CameraDesc{});
  Renderer fresh{RenderOptions{400, 300}, default_mesh_dir()};
  // WHEN both draw an empty ground from a camera that sees the ground below the horizon and the
  // sky above it (the rows under the horizon are not cleared: the ground is drawn over them)
  Snapshot empty;
  empty.ground = true;
  const Camera horizon(Eigen::Vector3d(0, -6, 1.5), Eigen::Vector3d(0, 0, 1.2), 55.0, 400, 300);
  const RenderList list = fresh.render_list(empty, horizon, CameraDesc{});
  ASSERT_GT(list.sky_from, 0.3f);
  ASSERT_LT(list.sky_from, 0.7f);
  const Image a = used.render(empty, horizon, CameraDesc{}), b = fresh.render(empty, horizon, CameraDesc{});
  // THEN the images are the same pixels: ground below, sky above, no trace of the drones
  EXPECT_TRUE(compare_images(a, b, CompareOptions{0, 0, 0.0}).pass);
  const auto* top = a.at(200, 5);
  EXPECT_GT(top[2], top[0] + 40) << "sky at the top";
  const auto* bottom = a.at(200, 295);
  EXPECT_GT(bottom[1], bottom[2]) << "ground at the bottom";
}

// The comparator, on real renders.
TEST(Render, TheDronesCulledPartsAreWoundOutward) {
  // GIVEN the meshes whose back faces the renderer culls (the drones' parts)
  for (const char* name : {"body", "arm", "motor", "propeller", "body_lo", "motor_lo", "propeller_lo"}) {
    const TriangleMesh mesh = load_triangle_mesh(default_mesh_dir() + "/" + name + ".obj");
    ASSERT_GT(mesh.triangles(), 0u) << name;
    // WHEN their signed volume is summed (the divergence theorem: each counter-clockwise
    // triangle's tetrahedron with the origin) and each edge is looked for with its reverse
    double volume = 0.0;
    std::map<std::pair<std::array<float, 3>, std::array<float, 3>>, int> edges;
    const std::vector<float>& v = mesh.vertices;
    for (std::size_t i = 0; i + 8 < v.size(); i += 9) {
      const Eigen::Vector3d a(v[i], v[i + 1], v[i + 2]), b(v[i + 3], v[i + 4], v[i + 5]), c(v[i + 6], v[i + 7], v[i + 8]);
      volume += a.dot(b.cross(c)) / 6.0;
      for (int k = 0; k < 3; ++k) {
        const std::size_t p = i + 3 * k, q = i + 3 * ((k + 1) % 3);
        ++edges[{{v[p], v[p + 1], v[p + 2]}, {v[q], v[q + 1], v[q + 2]}}];
      }
    }
    long open = 0;
    for (const auto& [edge, count] : edges) open += edges.count({edge.second, edge.first}) == 0;
    // THEN every one encloses a positive volume (faces outward: an inside-out mesh is negative),
    // and each is closed but the arm, open only at its ends (inside the hub and the motor)
    EXPECT_GE(volume, 0.0) << name;
    const std::string n = name;
    if (n != "propeller_lo") {  // (flat blades drawn two-sided, each face with its reverse: 0)
      EXPECT_GT(volume, 1e-4) << name;
    }
    EXPECT_EQ(open, n == "arm" ? 24 : 0) << name << (n == "arm" ? ": the tube's two end rings of 12 edges" : "");
  }
}

TEST(Render, TheShadowMapOutsideItsRegionIsNeverRead) {
  // GIVEN a renderer that has drawn nine drones spread over 8 m (its shadow map cleared and
  // drawn over most of its area), and one that has drawn nothing yet (its map never written)
  const auto snapshot = [](int n, double spread) {
    Snapshot snap;
    snap.ground = true;
    for (int i = 0; i < n; ++i) {
      DroneSnapshot d;
      d.p_W = Eigen::Vector3d(spread * (i % 3 - 1), spread * (i / 3 - 1), 1.0 + 0.2 * i);
      d.target = d.p_W + Eigen::Vector3d(0.5, 0, 0);
      d.arm_length = 0.2;
      d.prop_radius = 0.08;
      d.color = Eigen::Vector3d(0.9, 0.3, 0.2);
      for (int r = 0; r < 4; ++r) d.rotor_positions.col(r) = 0.2 * Eigen::Vector3d(std::cos(r * M_PI / 2 + M_PI / 4), std::sin(r * M_PI / 2 + M_PI / 4), 0);
      snap.drones.push_back(d);
    }
    return snap;
  };
  const Camera camera(Eigen::Vector3d(-3, -4, 3), Eigen::Vector3d(0, 0, 1), 55.0, 400, 300);
  gl();  // the program's context
  Renderer used{RenderOptions{400, 300}, default_mesh_dir()};
  used.render(snapshot(9, 4.0), camera, CameraDesc{});
  Renderer fresh{RenderOptions{400, 300}, default_mesh_dir()};
  // WHEN both draw one drone (its map's region a small part of the map)
  const Snapshot one = snapshot(1, 0.0);
  const RenderList list = fresh.render_list(one, camera, CameraDesc{});
  EXPECT_LT((list.shadow_region[2] - list.shadow_region[0]) * (list.shadow_region[3] - list.shadow_region[1]), 0.5f * 4.0f);
  const Image a = used.render(one, camera, CameraDesc{}), b = fresh.render(one, camera, CameraDesc{});
  // THEN the images are the same pixels (what lies outside the region, old shadows or nothing
  // at all, never reaches the image), and the drone's shadow is in both
  EXPECT_TRUE(compare_images(a, b, CompareOptions{0, 0, 0.0}).pass);
  long dark = 0;
  for (int y = 150; y < 300; ++y) {
    for (int x = 0; x < 400; ++x) dark += a.at(x, y)[1] < 90;
  }
  EXPECT_GT(dark, 20) << "a shadow on the ground";
}

TEST(Comparator, IdenticalImagesPass) {
  const Image a = render_scene(golden_scene("closeup"));
  const CompareResult r = compare_images(a, a);
  EXPECT_TRUE(r.pass);
  EXPECT_EQ(r.failing, 0);
}

TEST(Comparator, OnePixelChangePasses) {
  const Image a = render_scene(golden_scene("closeup"));
  Image b = a;
  std::uint8_t* p = b.at(200, 150);
  p[0] = static_cast<std::uint8_t>(255 - p[0]);
  p[1] = static_cast<std::uint8_t>(255 - p[1]);
  const CompareResult r = compare_images(b, a);
  EXPECT_TRUE(r.pass);
  EXPECT_LE(r.failing, 1);
}

TEST(Comparator, MovedDroneFails) {
  const Image a = render_scene(golden_scene("hover_side"));
  Scene moved = golden_scene("hover_side");
  moved.drones[0].init.p_W.x() += 0.15;
  moved.drones[0].target.x() += 0.15;
  EXPECT_FALSE(compare_images(render_scene(moved), a).pass);
}

TEST(Comparator, ChangedColourFails) {
  const Image a = render_scene(golden_scene("hover_side"));
  Scene recoloured = golden_scene("hover_side");
  recoloured.drones[0].color = {0.2, 0.3, 0.9};
  EXPECT_FALSE(compare_images(render_scene(recoloured), a).pass);
}

TEST(Comparator, MissingShadowFails) {
  const Image a = render_scene(golden_scene("swarm_top"));
  Scene unshadowed = golden_scene("swarm_top");
  unshadowed.camera.shadows = false;
  EXPECT_FALSE(compare_images(render_scene(unshadowed), a).pass);
}

TEST(Comparator, DifferentSizeFails) { EXPECT_FALSE(compare_images(Image(10, 10), Image(10, 11)).pass); }

namespace {
/// Counts the frames it is given, rendering each (what capture does, without files).
struct RenderingSink final : FrameSink {
  long frames = 0;
  void frame(const Session& session, long) override {
    gl().renderer.render(session.world(), session.scene().camera);
    ++frames;
  }
  void finish() override {}
};
}  // namespace

TEST(Capture, FramesDoNotChangeTheSimulation) {
  test::TempDir plain("cap_plain"), framed("cap_framed");
  const Scene s = load_scene(test::source_path("scenes/gust_rejection.yaml"));
  RunOptions o;
  o.duration = 2.0;
  o.out_dir = plain.str();
  run_scene(s, o);
  RenderingSink sink;
  o.out_dir = framed.str();
  o.frames = &sink;
  o.fps = 15.0;
  run_scene(s, o);
  EXPECT_EQ(sink.frames, 31);  // t = 0, 1/15, ..., 2
  EXPECT_EQ(test::read_file(plain.str() + "/telemetry.csv"), test::read_file(framed.str() + "/telemetry.csv"));
}
