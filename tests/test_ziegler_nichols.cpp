// Ziegler-Nichols in simulation, checked against the Routh-Hurwitz limit of the altitude loop.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/ziegler_nichols.hpp"
#include "support.hpp"

using namespace dronesim;

// Altitude with P-only control, drag b and motor lag tau (linearised, the thrust c_f w^2 follows
// its command through 1/(tau s + 1), as the rotor speed does):
//   tau m s^3 + (m + b tau) s^2 + b s + K_p = 0
// Routh: K_u = b (m + b tau) / (tau m), oscillating at w_u = sqrt(b / (tau m)).
TEST(ZieglerNichols, AltitudeUltimateGainMatchesRouth) {
  const Scene s = load_scene(test::source_path("scenes/gust_rejection.yaml"));
  const ZieglerNicholsResult r = ziegler_nichols(s, 0, 2);
  ASSERT_TRUE(r.found);
  const QuadrotorModel& q = *s.drones[0].model;
  const double m = q.mass, b = q.drag_linear.z();
  const double tau = q.motor_tau;
  const double ku = b * (m + b * tau) / (tau * m);
  const double tu = 2 * M_PI / std::sqrt(b / (tau * m));
  EXPECT_NEAR(r.ku, ku, 0.15 * ku);
  EXPECT_NEAR(r.tu, tu, 0.1 * tu);
  EXPECT_NEAR(r.gains.kp, 0.6 * r.ku, 1e-12);
  EXPECT_NEAR(r.gains.ki, 1.2 * r.ku / r.tu, 1e-12);
  EXPECT_NEAR(r.gains.kd, 0.075 * r.ku * r.tu, 1e-12);
}
