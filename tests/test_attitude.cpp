// Geometric attitude control: e_R and e_w on hand-built rotations; closed-loop convergence on
// a rigid body (RK4, no Bullet) from many attitude pairs, with quaternion signs flipped.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controllers/attitude_control.hpp"
#include "controllers/position_control.hpp"
#include "controllers/so3.hpp"
#include "support.hpp"

using namespace dronesim::ctrl;
using dronesim::test::rk4_rotation;
using dronesim::test::RotationState;

namespace {
Eigen::Matrix3d rot(const Eigen::Vector3d& axis, double angle) { return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix(); }
}  // namespace

TEST(AttitudeErrors, RollAboutXGivesSineOfTheAngle) {
  // R = Rx(0.3), R_d = I: e_R = 1/2 (R - R^T)^vee = (sin 0.3, 0, 0).
  const AttitudeErrors e =
      attitude_errors(rot({1, 0, 0}, 0.3), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(e.e_R.x(), std::sin(0.3), 1e-12);
  EXPECT_NEAR(e.e_R.y(), 0.0, 1e-12);
  EXPECT_NEAR(e.e_R.z(), 0.0, 1e-12);
}

TEST(AttitudeErrors, RelativeYawBetweenTwoHeadings) {
  // R = Rz(1.0), R_d = Rz(0.4): the error is a 0.6 rad yaw, e_R = (0, 0, sin 0.6).
  const AttitudeErrors e = attitude_errors(rot({0, 0, 1}, 1.0), Eigen::Vector3d::Zero(), rot({0, 0, 1}, 0.4), Eigen::Vector3d::Zero());
  EXPECT_NEAR(e.e_R.z(), std::sin(0.6), 1e-12);
  EXPECT_NEAR(e.e_R.head<2>().norm(), 0.0, 1e-12);
}

TEST(AttitudeErrors, ErrorIsExpressedInTheBodyFrame) {
  // Body yawed by 90 deg, desired: yawed 90 deg then pitched 0.2 about the (new) body y.
  // Relative rotation R_d^T R = Ry(-0.2): e_R = (0, -sin 0.2, 0) in the body frame.
  const Eigen::Matrix3d R = rot({0, 0, 1}, M_PI / 2);
  const Eigen::Matrix3d R_d = R * rot({0, 1, 0}, 0.2);
  const AttitudeErrors e = attitude_errors(R, Eigen::Vector3d::Zero(), R_d, Eigen::Vector3d::Zero());
  EXPECT_NEAR(e.e_R.y(), -std::sin(0.2), 1e-12);
  EXPECT_NEAR(e.e_R.x(), 0.0, 1e-12);
}

TEST(AttitudeErrors, RateErrorSubtractsTheDesiredRateInTheBodyFrame) {
  // R = R_d: e_w = w - w_d.
  const Eigen::Matrix3d R = rot({1, 2, 3}, 0.7);
  const AttitudeErrors same = attitude_errors(R, {1, 2, 3}, R, {0, 0, 1});
  EXPECT_NEAR((same.e_w - Eigen::Vector3d(1, 2, 2)).norm(), 0.0, 1e-12);
  // R = Rz(pi/2) R_d: the desired rate about desired x appears about body -y.
  const AttitudeErrors turned = attitude_errors(rot({0, 0, 1}, M_PI / 2), Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), {1, 0, 0});
  EXPECT_NEAR((turned.e_w - Eigen::Vector3d(0, 1, 0)).norm(), 0.0, 1e-12);
}

TEST(GeometricTorque, CancelsTheGyroscopicTermAtZeroError) {
  const Eigen::Matrix3d J = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  const Eigen::Vector3d w(1.0, -2.0, 0.5);
  const Eigen::Matrix3d R = rot({1, 1, 0}, 0.3);
  // With R = R_d and w = w_d (constant), tau must equal w x J w (pure feed-forward).
  const Eigen::Vector3d tau = geometric_torque({}, J, R, w, R, w, Eigen::Vector3d::Zero());
  EXPECT_NEAR((tau - w.cross(J * w)).norm(), 0.0, 1e-12);
}

TEST(GeometricTorque, SameTorqueForEitherQuaternionSign) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  const Eigen::Matrix3d J = Eigen::Vector3d(0.01, 0.01, 0.018).asDiagonal();
  for (int i = 0; i < 50; ++i) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Quaterniond qd = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Quaterniond q_neg(-q.w(), -q.x(), -q.y(), -q.z());
    const Eigen::Vector3d w(n(rng), n(rng), n(rng));
    const Eigen::Vector3d a = geometric_torque({}, J, q.toRotationMatrix(), w, qd.toRotationMatrix(), {}, {});
    const Eigen::Vector3d b = geometric_torque({}, J, q_neg.toRotationMatrix(), w, qd.toRotationMatrix(), {}, {});
    EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
  }
}

// Closed loop on a rigid body: from many attitude pairs (all sign combinations of the
// quaternions), the geometric controller drives the attitude error below 1e-3 rad in 8 s.
// Pairs within 10 deg of the unstable 180 deg equilibrium are left out (almost-global, not global).
TEST(GeometricAttitude, ConvergesFromManyAttitudePairs) {
  const Eigen::Matrix3d J = Eigen::Vector3d(0.01, 0.01, 0.018).asDiagonal();
  AttitudeGains gains;
  gains.k_R = {2.25, 2.25, 1.15};
  gains.k_w = {0.24, 0.24, 0.23};
  std::mt19937 rng(42);
  std::normal_distribution<double> n;
  int tested = 0;
  double worst = 0.0;
  for (int i = 0; i < 60; ++i) {
    const Eigen::Quaterniond q0 = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    const Eigen::Quaterniond qd = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
    if (rotation_angle(q0.toRotationMatrix(), qd.toRotationMatrix()) > M_PI - 0.17) continue;
    for (double s0 : {1.0, -1.0}) {
      for (double sd : {1.0, -1.0}) {
        const Eigen::Quaterniond start(s0 * q0.w(), s0 * q0.x(), s0 * q0.y(), s0 * q0.z());
        const Eigen::Quaterniond goal(sd * qd.w(), sd * qd.x(), sd * qd.y(), sd * qd.z());
        const Eigen::Matrix3d R_d = goal.toRotationMatrix();
        RotationState s;
        s.q = start;
        s = rk4_rotation(
            s, J,
            [&](const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
              return geometric_torque(gains, J, q.toRotationMatrix(), w, R_d, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
            },
            0.002, 4000);
        worst = std::max(worst, rotation_angle(s.q.toRotationMatrix(), R_d));
        ++tested;
      }
    }
  }
  EXPECT_GT(tested, 200);
  EXPECT_LT(worst, 1e-3);
}

TEST(GeometricAttitude, TracksAConstantYawRate) {
  // Desired attitude turning at 1 rad/s about z; with the w_d feed-forward the error stays small.
  const Eigen::Matrix3d J = Eigen::Vector3d(0.01, 0.01, 0.018).asDiagonal();
  AttitudeGains gains;
  gains.k_R = {2.25, 2.25, 1.15};
  gains.k_w = {0.24, 0.24, 0.23};
  RotationState s;
  s.w = {0, 0, 1};
  double t = 0.0;
  const double dt = 0.002;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Matrix3d R_d = rot({0, 0, 1}, t);
    s = rk4_rotation(
        s, J,
        [&](const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
          return geometric_torque(gains, J, q.toRotationMatrix(), w, R_d, {0, 0, 1}, Eigen::Vector3d::Zero());
        },
        dt, 1);
    t += dt;
  }
  EXPECT_LT(rotation_angle(s.q.toRotationMatrix(), rot({0, 0, 1}, t)), 0.01);
}

TEST(AttitudeFromForce, PointsBodyZAlongTheForceAndHonoursTheTiltLimit) {
  const Eigen::Matrix3d R = attitude_from_force({1.0, 0.0, 9.81}, 0.5, 1.0);
  EXPECT_NEAR((R.col(2) - Eigen::Vector3d(1.0, 0.0, 9.81).normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // Heading (Lee's construction): body y is perpendicular to b1c = (cos 0.5, sin 0.5, 0), so
  // body x lies in the plane of b1c and b3; with a vertical force it points exactly at yaw 0.5.
  EXPECT_NEAR(R.col(1).dot(Eigen::Vector3d(std::cos(0.5), std::sin(0.5), 0.0)), 0.0, 1e-12);
  const Eigen::Matrix3d level = attitude_from_force({0.0, 0.0, 9.81}, 0.5, 1.0);
  EXPECT_NEAR(std::atan2(level(1, 0), level(0, 0)), 0.5, 1e-12);
  // A sideways demand beyond the limit is capped at the limit, same horizontal direction.
  const Eigen::Matrix3d capped = attitude_from_force({10.0, 10.0, 1.0}, 0.0, 0.5);
  EXPECT_NEAR(std::acos(capped(2, 2)), 0.5, 1e-12);
  EXPECT_NEAR(capped(0, 2), capped(1, 2), 1e-12);
}

TEST(VerticalPriority, KeepsTheVerticalForceAndCutsTheHorizontalToTheTiltCone) {
  const double tilt = 0.6, f_max = 40.0, m_g = 9.81;
  // Inside the cone: unchanged
  const ThrustLimit inside = limit_thrust_vector(Eigen::Vector3d(2.0, 1.0, m_g), tilt, f_max, 0.1 * m_g);
  EXPECT_EQ(inside.f_W, Eigen::Vector3d(2.0, 1.0, m_g));
  EXPECT_FALSE(inside.horizontal_limited);
  EXPECT_FALSE(inside.vertical_limited);
  // A far move's demand: f_z kept, |f_h| = f_z tan(tilt) in the demand's direction, so that
  // the force's angle from vertical is exactly the limit (projecting it instead would climb)
  const ThrustLimit far = limit_thrust_vector(Eigen::Vector3d(30.0, 40.0, m_g), tilt, f_max, 0.1 * m_g);
  EXPECT_DOUBLE_EQ(far.f_W.z(), m_g);
  EXPECT_NEAR(far.f_W.head<2>().norm(), m_g * std::tan(tilt), 1e-12);
  EXPECT_NEAR(far.f_W.x() / far.f_W.y(), 0.75, 1e-12);
  EXPECT_NEAR(std::acos(far.f_W.normalized().z()), tilt, 1e-12);
  EXPECT_TRUE(far.horizontal_limited);
  EXPECT_FALSE(far.vertical_limited);
  // The thrust for that force at the capped attitude puts exactly f_z upwards
  const PositionController pc(VehicleParams{}, PositionGains{});
  const Eigen::Matrix3d R = attitude_from_force(far.f_W, 0.0, tilt);
  EXPECT_NEAR(pc.thrust_for(far.f_W, R) * R(2, 2), m_g, 1e-9);
  // More vertical force than the rotors have: a horizontal margin is kept (0.5 f_max, or the
  // demand if less), the vertical part takes the rest, and the limit is reported
  const ThrustLimit climb = limit_thrust_vector(Eigen::Vector3d(3.0, 0.0, 60.0), tilt, f_max, 0.1 * m_g);
  EXPECT_TRUE(climb.vertical_limited);
  EXPECT_NEAR(climb.f_W.z(), std::sqrt(f_max * f_max - 9.0), 1e-12);
  EXPECT_NEAR(climb.f_W.x(), 3.0, 1e-12);
  const ThrustLimit climb_far = limit_thrust_vector(Eigen::Vector3d(100.0, 0.0, 60.0), tilt, f_max, 0.1 * m_g);
  EXPECT_NEAR(climb_far.f_W.z(), std::sqrt(0.75) * f_max, 1e-12);
  EXPECT_NEAR(climb_far.f_W.norm(), f_max, 1e-9);  // the horizontal part gets the margin, all of it
}
