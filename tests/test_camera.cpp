// Camera math without GL: the ray through a pixel and the projection of a point invert each
// other, the centre pixel looks at the target, and a ray meets a horizontal plane where it should.
#include <gtest/gtest.h>

#include "render/camera.hpp"

using namespace dronesim;

TEST(Camera, RayThroughProjectedPointPassesThroughIt) {
  const Camera cam(Eigen::Vector3d(-4, -3, 3), Eigen::Vector3d(0.5, 0.2, 1.5), 55.0, 640, 480);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 1.5), Eigen::Vector3d(-1, 0.5, 3)}) {
    const auto px = cam.project(p);
    ASSERT_TRUE(px);
    const Ray r = cam.ray(px->x(), px->y());
    // Distance from p to the ray's line.
    const Eigen::Vector3d d = p - r.origin;
    EXPECT_LT((d - d.dot(r.dir) * r.dir).norm(), 1e-9);
    EXPECT_GT(d.dot(r.dir), 0.0);
  }
}

TEST(Camera, CentrePixelLooksAtTheTargetAndYGoesDown) {
  const Camera cam(Eigen::Vector3d(-4, 0, 2), Eigen::Vector3d(0, 0, 2), 60.0, 400, 300);
  EXPECT_LT((cam.ray(200, 150).dir - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // The top edge of a 60 degree view is 30 degrees up; pixel rows grow downwards.
  const Eigen::Vector3d top = cam.ray(200, 0).dir;
  EXPECT_NEAR(std::atan2(top.z(), top.x()), M_PI / 6, 1e-12);
  EXPECT_LT(cam.ray(200, 299).dir.z(), 0.0);
  // The left edge is +y (the camera looks along +x, z up).
  EXPECT_GT(cam.ray(0, 150).dir.y(), 0.0);
}

TEST(Camera, RayMeetsHorizontalPlane) {
  const Ray r{Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(1, 0, -1).normalized()};
  const auto hit = intersect_horizontal(r, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_LT((*hit - Eigen::Vector3d(2, 0, 1)).norm(), 1e-12);
  EXPECT_FALSE(intersect_horizontal(r, 4.0));  // behind the origin
  EXPECT_FALSE(intersect_horizontal(Ray{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitX()}, 0.0));
}
