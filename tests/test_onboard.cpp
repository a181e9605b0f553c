// Onboard cameras through EGL (llvmpipe on CI): depth and segmentation against known geometry,
// the view rolling with the drone, the drone's own body left out, the files, determinism, and a
// golden strip of one view's RGB, depth and segmentation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "engine/runner.hpp"
#include "engine/scene.hpp"
#include "engine/session.hpp"
#include "golden.hpp"
#include "render/onboard.hpp"
#include "support.hpp"

namespace dronesim {
namespace {

Scene scene_from(const std::string& text) { return load_scene(YAML::Load(text), test::source_path("scenes/test.yaml")); }

std::string camera_scene(const std::string& drone_rpy, const std::string& extra = "") {
  return R"(
duration: 0.2
drones:
  - name: d0
    model: crazyflie
    position: [0, 0, 1]
    rpy: )" +
         drone_rpy + R"(
    sensors:
      - {type: camera, name: fpv, size: [96, 72], fov_deg: 90, rate_hz: 30, position: [0.06, 0, 0.02],
         rpy: [0, 0, 0], channels: [rgb, depth, segmentation], near: 0.05, far: 50, save: true}
)" + extra +
         R"(
obstacles:
  - {name: wall, shape: box, size: [0.2, 8, 4], position: [4, 0, 2], color: [0.8, 0.78, 0.74]}
  - {name: ball, shape: sphere, radius: 0.4, position: [2.5, -1, 0.6], color: [0.3, 0.6, 0.9]}
)";
}

/// The first frame (t = 0: the drone exactly where the scene puts it).
CameraImage first_frame(const Scene& scene) {
  Session s(scene, SessionOptions{});
  OnboardCameras cams(scene, {}, true);
  s.add_observer(&cams);
  return cams.images().at(0);
}

int at(const std::vector<std::int32_t>& v, int x, int y) { return v[static_cast<std::size_t>(y) * 96 + static_cast<std::size_t>(x)]; }

TEST(OnboardCamera, DepthAtTheCentreIsTheWallsDistanceAndItsIdIsTheWalls) {
  const Scene scene = scene_from(camera_scene("[0, 0, 0]"));
  const CameraImage img = first_frame(scene);
  ASSERT_EQ(img.depth.size(), 96u * 72u);
  // The wall's near face at x = 3.9, the camera at x = 0.06: 3.84 m along the optical axis,
  // the same in every pixel of the wall (depth is along the axis, not along the ray).
  EXPECT_NEAR(img.depth[36 * 96 + 48], 3.84, 0.01);
  EXPECT_NEAR(img.depth[30 * 96 + 20], 3.84, 0.01);
  EXPECT_EQ(at(img.segmentation, 48, 36), scene.obstacle_id(0));
  // The ground at the bottom; the sky at the top (the wall's top edge, 3 m above the camera and
  // 3.84 m away, is 38 deg up, inside the 45 deg half view); the ball somewhere.
  EXPECT_EQ(at(img.segmentation, 48, 71), 1);
  EXPECT_EQ(at(img.segmentation, 48, 0), 0);
  EXPECT_TRUE(std::isinf(img.depth[48]));
  bool ball = false;
  for (const std::int32_t id : img.segmentation) ball = ball || id == scene.obstacle_id(1);
  EXPECT_TRUE(ball);
}

/// The row where the ground (id 1) begins in column x, from the top.
int horizon(const CameraImage& img, int x) {
  for (int y = 0; y < 72; ++y) {
    if (at(img.segmentation, x, y) == 1) return y;
  }
  return 72;
}

TEST(OnboardCamera, TheViewRollsWithTheDrone) {
  // Looking away from the wall, the horizon: level, the same row at both edges; rolled 0.3 rad
  // right (about body x), the ground rises on the right of the image by tan(0.3) of the width.
  const CameraImage level = first_frame(scene_from(camera_scene("[0, 0, 3.14159]")));
  const CameraImage rolled = first_frame(scene_from(camera_scene("[0.3, 0, 3.14159]")));
  EXPECT_LE(std::abs(horizon(level, 5) - horizon(level, 90)), 1);
  const double rise = horizon(rolled, 5) - horizon(rolled, 90);
  EXPECT_NEAR(rise, std::tan(0.3) * 85.0, 4.0);
}

TEST(OnboardCamera, TheDronesOwnBodyIsNotDrawnButAnotherDroneIs) {
  // Looking straight down from inside the airframe: the ground, not its own arms; a drone 0.5 m
  // below fills the centre with its id.
  const std::string down = R"(
duration: 0.2
drones:
  - name: d0
    model: seed_quad
    position: [0, 0, 2]
    sensors: [{type: camera, name: down, size: [96, 72], fov_deg: 60, rpy: [0, 1.5708, 0], channels: [segmentation]}]
)";
  const Scene alone = scene_from(down);
  const CameraImage a = first_frame(alone);
  for (const std::int32_t id : a.segmentation) ASSERT_EQ(id, 1);
  const Scene with = scene_from(down + "  - {name: below, model: seed_quad, position: [0, 0, 1.4]}\n");
  const CameraImage b = first_frame(with);
  EXPECT_EQ(at(b.segmentation, 48, 36), with.drone_id(1));
}

TEST(OnboardCamera, FilesAreWrittenWholeAndTheSameEveryRun) {
  test::TempDir dir("onboard");
  const Scene scene = scene_from(camera_scene("[0, 0, 0]"));
  const auto run = [&](const std::string& sub) {
    RunOptions o;
    o.out_dir = (dir.path / sub).string();
    Session s(scene, SessionOptions{std::nullopt, o.out_dir});
    OnboardCameras cams(scene, {o.out_dir, false}, true);
    s.add_observer(&cams);
    s.step_until(0.2);
    s.finish();
    return o.out_dir + "/cameras/";
  };
  const std::string a = run("a"), b = run("b");
  // 30 Hz over 0.2 s: frames at t = 0, 1/30, ..., 6/30.
  for (const char* f : {"d0.fpv/rgb_000000.png", "d0.fpv/depth_000003.png", "d0.fpv/seg_000006.png", "ids.json"}) {
    EXPECT_EQ(test::read_file(a + f), test::read_file(b + f)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(a + "d0.fpv/rgb_000007.png"));
  EXPECT_FALSE(std::filesystem::exists(dir.path / "a" / "cameras.tmp"));
  int w = 0, h = 0;
  const std::vector<std::uint16_t> mm = read_png16(a + "d0.fpv/depth_000000.png", w, h);
  ASSERT_EQ(w, 96);
  EXPECT_NEAR(mm[36 * 96 + 48], 3840, 10);
  EXPECT_EQ(mm[48], 0);  // the sky: nothing within far
  const std::vector<std::uint16_t> ids = read_png16(a + "d0.fpv/seg_000000.png", w, h);
  EXPECT_EQ(ids[36 * 96 + 48], scene.obstacle_id(0));
  EXPECT_NE(test::read_file(a + "ids.json").find("\"name\": \"wall\""), std::string::npos);
}

TEST(OnboardCamera, TheFpvSceneFliesItsGatesCleanWithItsCameraAndImu) {
  // scenes/fpv.yaml: the pilot's camera takes its 30 frames a second, its model's IMU its 500
  // samples, and neither drone touches a gate.
  const Scene scene = load_scene(test::source_path("scenes/fpv.yaml"));
  Session s(scene, SessionOptions{});
  OnboardCameras cams(scene, {}, true);
  s.add_observer(&cams);
  s.step_until(scene.duration);
  ASSERT_EQ(cams.images().size(), 1u);
  EXPECT_EQ(cams.images()[0].samples, std::lround(30.0 * scene.duration) + 1);
  EXPECT_EQ(s.sensors()->readings()[0].samples, std::lround(500.0 * scene.duration) + 1);
  for (std::size_t i = 0; i < s.world().size(); ++i) {
    EXPECT_EQ(s.world().drone(i).obstacle_collisions, 0) << i;
    EXPECT_FALSE(s.world().drone(i).crashed) << i;
  }
}

/// RGB | depth as grey | segmentation in a colour per id, side by side.
Image strip(const CameraImage& img) {
  const int w = img.rgb.width, h = img.rgb.height;
  const Image depth = depth_as_grey(img), seg = segmentation_as_colours(img);
  Image out(3 * w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::copy_n(img.rgb.at(x, y), 3, out.at(x, y));
      std::copy_n(depth.at(x, y), 3, out.at(w + x, y));
      std::copy_n(seg.at(x, y), 3, out.at(2 * w + x, y));
    }
  }
  return out;
}

TEST(Golden, OnboardViewRgbDepthAndSegmentation) {
  const Scene scene =
      scene_from(camera_scene("[0, 0, 0]", "  - {name: d1, model: seed_quad, position: [2, 0.8, 1.2], color: [0.2, 0.5, 0.9]}"));
  test::expect_matches_golden("onboard", strip(first_frame(scene)));
}

}  // namespace
}  // namespace dronesim
