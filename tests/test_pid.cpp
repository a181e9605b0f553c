// PID: each term's sign and size against hand-worked cases, anti-windup, reset, bumpless gains.
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/pid.hpp"
#include "controllers/position_control.hpp"

using dronesim::ctrl::Pid;
using dronesim::ctrl::PidGains;
using dronesim::ctrl::PidLimits;

// The lesson's example: Kp = 4, Kd = 2, Ki = 1; at t = 0.5 s the error is 0.4 m, falling at
// 1.2 m/s, and the integral of the error is 0.3 m*s.
//   P = 4 * 0.4 = 1.6, I = 1 * 0.3 = 0.3, D = 2 * (-1.2) = -2.4, u = -0.5 (braking);
//   without D, u = 1.9.
TEST(Pid, LessonExampleAtHalfASecond) {
  // GIVEN the lesson's gains and an integral of 0.3 m*s built from three steps of e = 1 m, dt = 0.1 s
  Pid pid({4.0, 1.0, 2.0}, PidLimits{});
  for (int i = 0; i < 3; ++i) pid.update_with_rates(1.0, 0.0, 0.0, 0.0, 0.1);
  EXPECT_NEAR(pid.integral(), 0.3, 1e-12);
  // WHEN the error is 0.4 m (r = 1, y = 0.6) and y rises at 1.2 m/s (e_dot = -1.2)
  const double u = pid.update_with_rates(1.0, 0.6, 0.0, 1.2, 0.1);
  // THEN each term and the sum are as worked by hand
  EXPECT_NEAR(pid.p_term(), 4.0 * 0.4, 1e-12);
  EXPECT_NEAR(pid.d_term(), 2.0 * -1.2, 1e-12);
  EXPECT_NEAR(u, 4.0 * 0.4 + 0.3 + 2.0 * -1.2, 1e-12);
  EXPECT_LT(u, 0.0);                          // braking
  EXPECT_NEAR(u - pid.d_term(), 1.9, 1e-12);  // without D, still pushing forward
}

TEST(Pid, ProportionalTermOfTheLesson) {
  // 0.5 m below the setpoint with Kp = 4 gives 2 N up.
  Pid pid({4.0, 0.0, 0.0}, PidLimits{});
  EXPECT_NEAR(pid.update_with_rates(2.0, 1.5, 0.0, 0.0, 0.01), 2.0, 1e-12);
  // Above the setpoint it pushes down.
  EXPECT_NEAR(pid.update_with_rates(2.0, 2.5, 0.0, 0.0, 0.01), -2.0, 1e-12);
}

TEST(Pid, DerivativeBrakesTheApproach) {
  // 0.5 m below and approaching at 0.3 m/s: e_dot = -0.3, Kd = 2 -> -0.6 N.
  Pid pid({0.0, 0.0, 2.0}, PidLimits{});
  EXPECT_NEAR(pid.update_with_rates(2.0, 1.5, 0.0, 0.3, 0.01), -0.6, 1e-12);
}

TEST(Pid, DerivativeOnMeasurementHasNoSetpointKick) {
  Pid pid({0.0, 0.0, 1.0}, PidLimits{});
  pid.update(0.0, 0.0, 0.01);
  // A step in r with y unchanged leaves the D term at zero.
  pid.update(5.0, 0.0, 0.01);
  EXPECT_EQ(pid.d_term(), 0.0);
  // y moving up at 1 per second gives D = -1.
  pid.update(5.0, 0.01, 0.01);
  EXPECT_NEAR(pid.d_term(), -1.0, 1e-9);
}

TEST(Pid, DerivativeLowPassSmoothsNoise) {
  Pid raw({0.0, 0.0, 1.0}, PidLimits{});
  Pid filtered({0.0, 0.0, 1.0}, PidLimits{}, 0.05);
  double max_raw = 0.0, max_filtered = 0.0;
  for (int i = 0; i < 600; ++i) {
    const double y = (i % 2 ? 1e-3 : -1e-3);  // measurement noise only
    const double u_raw = raw.update(0.0, y, 0.001), u_filtered = filtered.update(0.0, y, 0.001);
    // (the first difference seeds the filter and passes whole: judged after six time constants)
    if (i < 300) continue;
    max_raw = std::max(max_raw, std::abs(u_raw));
    max_filtered = std::max(max_filtered, std::abs(u_filtered));
  }
  EXPECT_NEAR(max_raw, 2.0, 1e-9);
  EXPECT_LT(max_filtered, 0.1 * max_raw);
}

TEST(Pid, TheFirstDerivativeSeedsTheFilterInBothUpdates) {
  // One low-pass for both updates: the first derivative there is passes whole (no lag from a
  // zero start), the next moves it by dt / (tau_d + dt) of the difference.
  const double tau = 0.05, dt = 0.01, a = dt / (tau + dt);
  Pid rates({0.0, 0.0, 1.0}, PidLimits{}, tau), diffs({0.0, 0.0, 1.0}, PidLimits{}, tau);
  rates.update_with_rates(0.0, 0.0, 0.0, 2.0, dt);
  EXPECT_DOUBLE_EQ(rates.d_term(), -2.0);
  rates.update_with_rates(0.0, 0.0, 0.0, 1.0, dt);
  EXPECT_NEAR(rates.d_term(), -2.0 + a * (-1.0 + 2.0), 1e-12);
  // From measurements: none on the first sample, the first difference whole, then filtered.
  diffs.update(0.0, 0.0, dt);
  EXPECT_EQ(diffs.d_term(), 0.0);
  diffs.update(0.0, 0.02, dt);  // y rising at 2 per second
  EXPECT_NEAR(diffs.d_term(), -2.0, 1e-12);
  diffs.update(0.0, 0.03, dt);  // then at 1
  EXPECT_NEAR(diffs.d_term(), -2.0 + a * (-1.0 + 2.0), 1e-12);
  // After a reset the filter is seeded again
  diffs.reset();
  diffs.update(0.0, 0.0, dt);
  diffs.update(0.0, -0.01, dt);
  EXPECT_NEAR(diffs.d_term(), 1.0, 1e-12);
}

TEST(Pid, IntegralAccumulatesAndRemovesSteadyError) {
  Pid pid({0.0, 2.0, 0.0}, PidLimits{});
  for (int i = 0; i < 100; ++i) pid.update_with_rates(1.0, 0.5, 0.0, 0.0, 0.01);
  EXPECT_NEAR(pid.integral(), 2.0 * 0.5 * 1.0, 1e-12);
}

TEST(Pid, AntiWindupStopsTheIntegralWhileTheOutputSaturates) {
  // GIVEN an output limit of 1 and a large constant error (held on the ground)
  PidLimits lim;
  lim.u_max = 1.0;
  Pid with({0.2, 1.0, 0.0}, lim);
  Pid without({0.2, 1.0, 0.0}, lim);
  without.set_anti_windup(false);
  // WHEN held for 5 s at e = 2
  for (int i = 0; i < 500; ++i) {
    with.update_with_rates(2.0, 0.0, 0.0, 0.0, 0.01);
    without.update_with_rates(2.0, 0.0, 0.0, 0.0, 0.01);
  }
  // THEN with anti-windup the integral stopped near where the output hit the limit
  // (P = 0.4, so I stops once it reaches 0.6), without it it grew to Ki * e * t = 10.
  EXPECT_TRUE(with.saturated());
  EXPECT_LE(with.integral(), 0.6 + 0.02 + 1e-12);
  EXPECT_NEAR(without.integral(), 10.0, 1e-9);
}

TEST(Pid, ExternalSaturationStopsTheIntegralButLetsItUnwind) {
  Pid pid({0.0, 1.0, 0.0}, PidLimits{});
  for (int i = 0; i < 10; ++i) pid.update_with_rates(1.0, 0.0, 0.0, 0.0, 0.1);
  const double before = pid.integral();
  EXPECT_NEAR(before, 1.0, 1e-12);
  // Mixer saturated: a positive error must not wind further.
  pid.update_with_rates(1.0, 0.0, 0.0, 0.0, 0.1, true);
  EXPECT_EQ(pid.integral(), before);
  // A negative error still unwinds it.
  pid.update_with_rates(-1.0, 0.0, 0.0, 0.0, 0.1, true);
  EXPECT_NEAR(pid.integral(), before - 0.1, 1e-12);
}

TEST(Pid, IntegratorClamp) {
  PidLimits lim;
  lim.i_limit = 0.25;
  Pid pid({0.0, 1.0, 0.0}, lim);
  for (int i = 0; i < 100; ++i) pid.update_with_rates(1.0, 0.0, 0.0, 0.0, 0.1);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.25);
}

TEST(Pid, ResetClearsState) {
  Pid pid({1.0, 1.0, 1.0}, PidLimits{});
  for (int i = 0; i < 10; ++i) pid.update(1.0, 0.1 * i, 0.1);
  ASSERT_NE(pid.integral(), 0.0);
  pid.reset();
  EXPECT_EQ(pid.integral(), 0.0);
  // After reset the first derivative step is zero again (no stale measurement).
  pid.update(0.0, 3.0, 0.1);
  EXPECT_EQ(pid.d_term(), 0.0);
}

TEST(Pid, ChangingKiWhileRunningDoesNotJumpTheOutput) {
  Pid a({1.0, 1.0, 0.0}, PidLimits{});
  Pid b({1.0, 1.0, 0.0}, PidLimits{});
  for (int i = 0; i < 50; ++i) {
    a.update_with_rates(1.0, 0.2, 0.0, 0.0, 0.01);
    b.update_with_rates(1.0, 0.2, 0.0, 0.0, 0.01);
  }
  b.set_gains({1.0, 10.0, 0.0});  // ten times the integral gain
  // The next output only differs by what the new gain adds from now on (nothing yet).
  EXPECT_DOUBLE_EQ(a.update_with_rates(1.0, 0.2, 0.0, 0.0, 0.01), b.update_with_rates(1.0, 0.2, 0.0, 0.0, 0.01));
}

namespace {

struct Climb {
  double worst_brake = 0.0;  ///< largest deceleration while still climbing, m/s^2
  double overshoot = 0.0;    ///< m above the target
  double least_thrust = INFINITY;
};

/// A 1 kg point mass climbs 20 m from rest under the position loop's vertical force (f_z of the
/// ideal force; attitude taken as level), integrated at 1 kHz.
Climb climb(double brake_accel, double kp_x = 12.0) {
  using namespace dronesim::ctrl;
  VehicleParams v;
  v.mass = 1.0;
  v.max_thrust = 26.0;
  PositionGains g;
  g.kp = Eigen::Vector3d(kp_x, 12.0, 12.0);
  g.kd = Eigen::Vector3d::Constant(6.0);
  g.ki = Eigen::Vector3d::Zero();
  g.brake_accel = brake_accel;
  PositionController pc(v, g);
  State x;
  Setpoint sp;
  sp.p_W = Eigen::Vector3d(0, 0, 20);
  Climb c;
  const double dt = 1e-3;
  for (int k = 0; k < 20000; ++k) {
    const double thrust = std::clamp(pc.update(x, sp, dt, false).f_W.z(), 0.0, v.max_thrust);
    const double a = thrust / v.mass - v.gravity;
    if (x.v_W.z() > 0.05 && a < 0.0) c.worst_brake = std::max(c.worst_brake, -a);
    if (x.v_W.z() > 0.05) c.least_thrust = std::min(c.least_thrust, thrust);
    x.v_W.z() += a * dt;
    x.p_W.z() += x.v_W.z() * dt;
    c.overshoot = std::max(c.overshoot, x.p_W.z() - 20.0);
  }
  return c;
}

}  // namespace

TEST(PositionLoop, BrakeAccelPlansTheApproachSoTheClimbIsBrakedAtThatDeceleration) {
  // GIVEN a 20 m climb with K_p = 12, K_d = 6 (k = 2 1/s)
  // WHEN the approach is planned for 3 m/s^2 of braking
  const Climb planned = climb(3.0);
  // THEN it brakes at about that (the PD follows the planned speed with a lag of m/K_d = 1/6 s,
  // so it runs late and brakes up to a third harder: measured 3.97), keeps its thrust well above
  // zero, and arrives without overshoot
  EXPECT_LT(planned.worst_brake, 3.0 * 1.4);
  EXPECT_GT(planned.least_thrust, 1.0 * (9.81 - 3.0 * 1.4));
  EXPECT_LT(planned.overshoot, 0.02);
  // and the plan follows the gains along the error: a stiffer x axis does not slow a climb
  const Climb stiff_x = climb(3.0, 40.0);
  EXPECT_DOUBLE_EQ(stiff_x.worst_brake, planned.worst_brake);
  EXPECT_DOUBLE_EQ(stiff_x.overshoot, planned.overshoot);
  // while the plain PD brakes with the rotors idle (g and more) and overshoots
  const Climb plain = climb(INFINITY);
  EXPECT_GT(plain.worst_brake, 9.0);
  EXPECT_LT(plain.least_thrust, 0.5);
  EXPECT_GT(plain.overshoot, 0.5);
}
