// Downwash (engine/downwash.hpp): the grid finds the same wakes as every pair does, the formula
// is gym-pybullet-drones', and in the Bullet world a Crazyflie under another needs more thrust
// by the model's amount while the upper one does not.
#include <gtest/gtest.h>

#include <random>

#include "engine/world.hpp"
#include "support.hpp"

using namespace dronesim;

TEST(Downwash, PairForceIsTheGymPybulletDronesFormula) {
  Downwash dw(DownwashDesc{true, Eigen::Vector3d(2267.18, 0.16, -0.11), 5.0});
  WakeSource up;
  up.prop_radius = 0.0231;
  up.thrust = up.hover_thrust = 0.265;
  // dz = 1 m, r = 3 cm: alpha = 2267.18 (0.0231 / 4)^2, beta = 0.16 - 0.11 = 0.05 m.
  const double alpha = 2267.18 * std::pow(0.0231 / 4.0, 2);
  EXPECT_NEAR(dw.pair_force(up, 1.0, 0.03).z(), -alpha * std::exp(-0.5 * std::pow(0.03 / 0.05, 2)), 1e-12);
  EXPECT_EQ(dw.pair_force(up, -0.5, 0.0).z(), 0.0);  // only drones below feel it
  EXPECT_EQ(dw.pair_force(up, 6.0, 0.0).z(), 0.0);   // beyond max_height
  up.thrust = 0.0;
  EXPECT_EQ(dw.pair_force(up, 1.0, 0.0).z(), 0.0);  // a stopped rotor makes no wake
}

TEST(Downwash, GridFindsWhatEveryPairFinds) {
  // GIVEN 400 drones scattered in a 20 x 20 x 4 m box
  Downwash dw(DownwashDesc{true, Eigen::Vector3d(2267.18, 0.16, -0.11), 3.0});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> xy(-10.0, 10.0), z(0.5, 4.5);
  std::vector<WakeSource> drones(400);
  for (WakeSource& d : drones) {
    d.p_W = Eigen::Vector3d(xy(rng), xy(rng), z(rng));
    d.prop_radius = 0.0231;
    d.thrust = d.hover_thrust = 0.265;
  }
  // A column above one drone, so that some wakes are strong.
  for (int k = 1; k <= 3; ++k) drones[k].p_W = drones[0].p_W + Eigen::Vector3d(0.01 * k, 0.0, 0.4 * k);
  const auto matches_brute_force = [&](const char* when) {
    std::vector<Eigen::Vector3d> grid;
    dw.forces(drones, grid);
    double strongest = 0.0;
    for (std::size_t i = 0; i < drones.size(); ++i) {
      Eigen::Vector3d brute = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < drones.size(); ++j) {
        if (j == i) continue;
        brute += dw.pair_force(drones[j], drones[j].p_W.z() - drones[i].p_W.z(), (drones[j].p_W - drones[i].p_W).head<2>().norm());
      }
      EXPECT_NEAR((grid[i] - brute).norm(), 0.0, 1e-12 * (1.0 + brute.norm())) << when << " " << i;
      strongest = std::max(strongest, brute.norm());
    }
    EXPECT_GT(strongest, 0.05) << when;
  };
  // THEN the grid's sums equal the brute-force O(N^2) sums: at first (a full sort),
  matches_brute_force("first");
  // after every drone moved a little, many into other cells (the kept order, insertion-sorted),
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  for (WakeSource& d : drones) d.p_W += Eigen::Vector3d(jitter(rng), jitter(rng), 0.0);
  matches_brute_force("moved");
  // and after all of them jumped (past the insertion sort's budget: a full sort again)
  for (std::size_t k = 4; k < drones.size(); ++k) drones[k].p_W.head<2>() = Eigen::Vector2d(xy(rng), xy(rng));
  matches_brute_force("jumped");
}

TEST(Downwash, TheLowerCrazyflieNeedsMoreThrustByTheModelsAmount) {
  // GIVEN two Crazyflies hovering 1 m apart vertically, with downwash on
  test::TempDir dir("downwash");
  const Scene s = load_scene(dir.write("d.yaml", R"(
name: stack
duration: 20
world: {downwash: {enabled: true}}
drones:
  - {name: low, model: crazyflie, position: [0, 0, 1]}
  - {name: high, model: crazyflie, position: [0, 0, 2]}
  - {name: alone, model: crazyflie, position: [3, 0, 1]}
)"));
  World w(s, 0);
  for (int k = 0; k < 20000; ++k) w.step();  // the integrator takes up the wake (clamped at 3 cm)
  const auto thrust = [&](std::size_t i) {
    const QuadrotorModel& m = w.drone(i).quad->model();
    return m.c_f * w.drone(i).quad->mean_rotor_speeds().cwiseAbs2().sum();
  };
  // THEN the lower one carries its weight plus the wake at the separation it flies at:
  // alpha = 2267.18 (R / 4 dz)^2 (0.0756 N at dz = 1 m), times the Gaussian of its offset
  const Eigen::Vector3d d = w.drone(1).quad->state().p_W - w.drone(0).quad->state().p_W;
  const double beta = 0.16 * d.z() - 0.11;
  const double wake = 2267.18 * std::pow(0.0231 / (4.0 * d.z()), 2) * std::exp(-0.5 * d.head<2>().squaredNorm() / (beta * beta)) *
                      thrust(1) / (0.027 * 9.81);
  EXPECT_NEAR(d.z(), 1.0, 0.01);
  EXPECT_NEAR(wake, 0.0756, 0.003);
  EXPECT_NEAR(thrust(0) - thrust(2), wake, 0.01 * wake);
  EXPECT_NEAR(thrust(1), thrust(2), 1e-3 * thrust(2));
  for (std::size_t i : {0, 1}) EXPECT_LT((w.drone(i).quad->state().p_W - w.drone(i).setpoint.p_W).norm(), 0.01);
}
