// Mixer: Fbar derived from geometry equals the lesson's matrix; hover and roll examples from
// first principles; the saturation policy keeps attitude.
#include <gtest/gtest.h>

#include <cmath>

#include "drones/model.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {
QuadrotorModel seed() { return load_model(test::source_path("assets/drones/seed_quad.yaml")); }
constexpr double kG = 9.81;
}  // namespace

TEST(Mixer, SeedQuadMatrixEqualsTheLessons) {
  // The lesson's Fbar for a "+" quad (cf = 1e-5, cd = 1e-6, L = 0.25):
  //   [ cf    cf     cf    cf   ]
  //   [ 0    -cf L   0     cf L ]
  //   [ cf L  0     -cf L  0    ]
  //   [-cd    cd    -cd    cd   ]
  const double cf = 1e-5, cd = 1e-6, L = 0.25;
  Eigen::Matrix4d lesson;
  lesson << cf, cf, cf, cf, 0, -cf * L, 0, cf * L, cf * L, 0, -cf * L, 0, -cd, cd, -cd, cd;
  const Mixer m = seed().mixer();
  EXPECT_NEAR((m.matrix() - lesson).cwiseAbs().maxCoeff(), 0.0, 1e-18);
}

TEST(Mixer, InverseRoundTrip) {
  for (const char* name : {"seed_quad", "crazyflie"}) {
    const Mixer m = load_model(test::source_path(std::string("assets/drones/") + name + ".yaml")).mixer();
    EXPECT_NEAR((m.matrix() * m.inverse() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-9) << name;
    EXPECT_NEAR((m.inverse() * m.matrix() - Eigen::Matrix4d::Identity()).norm(), 0.0, 1e-9) << name;
  }
}

TEST(Mixer, HoverSpeedsFromFirstPrinciples) {
  // Each rotor carries m g / 4 = 2.4525 N; w = sqrt(T / cf) = sqrt(245250) = 495.227 rad/s = 4729.1 rpm.
  const QuadrotorModel q = seed();
  const Allocation a = q.mixer().allocate({q.mass * kG, 0, 0, 0});
  const double w_hover = std::sqrt(q.mass * kG / 4.0 / q.c_f);
  EXPECT_NEAR(w_hover, 495.227, 1e-3);
  EXPECT_NEAR(w_hover * 60.0 / (2 * M_PI), 4729.0, 1.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(a.w_cmd[i], w_hover, 1e-9);
  EXPECT_FALSE(a.saturated);
  EXPECT_NEAR(q.hover_speed(), w_hover, 1e-9);
}

TEST(Mixer, LessonRollTorqueExample) {
  // tau_x = 0.5 N*m at hover: row 2 gives -cf L (u2 - u4) = 0.5, so u4 - u2 = 0.5 / (cf L)
  // = 200000 (rad/s)^2 (the lesson prints 200); u2 = 245250 - 100000, u4 = 245250 + 100000:
  // w2 = 381.1 rad/s (-114.1), w4 = 587.6 rad/s (+92.3), not "about 14 rad/s each".
  const QuadrotorModel q = seed();
  const Allocation a = q.mixer().allocate({q.mass * kG, 0.5, 0, 0});
  const double u_h = q.mass * kG / 4.0 / q.c_f;
  EXPECT_NEAR(a.u[3] - a.u[1], 0.5 / (q.c_f * 0.25), 1e-6);
  EXPECT_NEAR(a.w_cmd[1], std::sqrt(u_h - 1e5), 1e-9);
  EXPECT_NEAR(a.w_cmd[3], std::sqrt(u_h + 1e5), 1e-9);
  EXPECT_NEAR(a.w_cmd[1], 381.12, 0.01);
  EXPECT_NEAR(a.w_cmd[3], 587.58, 0.01);
  // Direction: rotor 2 (at -y) slows, rotor 4 (at +y) speeds up; 1 and 3 stay at hover.
  EXPECT_LT(a.w_cmd[1], q.hover_speed());
  EXPECT_GT(a.w_cmd[3], q.hover_speed());
  EXPECT_NEAR(a.w_cmd[0], q.hover_speed(), 1e-9);
  EXPECT_NEAR(a.w_cmd[2], q.hover_speed(), 1e-9);
  // The torque the rotors make: +x, so the +y side rises (right-hand rule about +x).
  EXPECT_NEAR((a.achieved - Eigen::Vector4d(q.mass * kG, 0.5, 0, 0)).norm(), 0.0, 1e-9);
}

TEST(MixerSaturation, TooMuchThrustKeepsTheTorque) {
  // GIVEN a request above the rotors' total thrust, with roll and pitch torque
  const QuadrotorModel q = seed();
  const Eigen::Vector4d req(40.0, 0.3, -0.2, 0.0);
  // WHEN allocated
  const Allocation a = q.mixer().allocate(req);
  // THEN roll and pitch torques are delivered exactly, thrust is cut, saturation reported
  EXPECT_TRUE(a.saturated);
  EXPECT_NEAR(a.achieved[1], 0.3, 1e-9);
  EXPECT_NEAR(a.achieved[2], -0.2, 1e-9);
  EXPECT_LT(a.achieved[0], q.max_thrust());
  EXPECT_GT(a.achieved[0], 0.5 * q.max_thrust());
  EXPECT_LE(a.w_cmd.maxCoeff(), q.w_max + 1e-9);
}

TEST(MixerSaturation, ZeroThrustIsRaisedToCarryTheTorque) {
  const QuadrotorModel q = seed();
  const Allocation a = q.mixer().allocate({0.0, 0.0, 0.4, 0.0});
  EXPECT_TRUE(a.saturated);
  EXPECT_NEAR(a.achieved[2], 0.4, 1e-9);
  EXPECT_GT(a.achieved[0], 0.0);
  EXPECT_GE(a.w_cmd.minCoeff(), 0.0);
}

TEST(MixerSaturation, ImpossibleTorqueIsScaledKeepingItsDirection) {
  const QuadrotorModel q = seed();
  const Allocation a = q.mixer().allocate({q.mass * kG, 30.0, 10.0, 0.0});
  EXPECT_TRUE(a.saturated);
  EXPECT_NEAR(a.achieved[1] / a.achieved[2], 3.0, 1e-6);
  EXPECT_LT(a.achieved[1], 30.0);
  EXPECT_GT(a.achieved[1], 1.0);
}

TEST(MixerSaturation, YawGivesWayFirst) {
  const QuadrotorModel q = seed();
  // Yaw authority is small (c_d / c_f = 0.1 m): 2 N*m of yaw cannot be had at hover.
  const Allocation a = q.mixer().allocate({q.mass * kG, 0.5, 0.0, 2.0});
  EXPECT_TRUE(a.saturated);
  EXPECT_NEAR(a.achieved[0], q.mass * kG, 1e-9);
  EXPECT_NEAR(a.achieved[1], 0.5, 1e-9);
  EXPECT_GT(a.achieved[3], 0.0);
  EXPECT_LT(a.achieved[3], 2.0);
}

TEST(MixerSaturation, WithinLimitsNothingChanges) {
  const QuadrotorModel q = seed();
  const Eigen::Vector4d req(12.0, 0.2, -0.1, 0.05);
  const Allocation a = q.mixer().allocate(req);
  EXPECT_FALSE(a.saturated);
  EXPECT_NEAR((a.achieved - req).norm(), 0.0, 1e-9);
}
