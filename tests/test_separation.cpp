// The swarm's closest approach: the grid (large swarms) finds what every pair finds.
#include <gtest/gtest.h>

#include <random>

#include "engine/separation.hpp"

using dronesim::SeparationTracker;

TEST(SeparationTracker, TheGridFindsThePairThatEveryPairFinds) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 40.0);
  for (int trial = 0; trial < 5; ++trial) {
    // 400 drones (past the brute-force size) in a 40 m cube, over three samples.
    SeparationTracker grid;
    double best = 1e300;
    std::size_t a = 0, b = 0;
    double at = -1.0;
    for (int k = 0; k < 3; ++k) {
      std::vector<Eigen::Vector3d> p(400);
      for (auto& q : p) q = Eigen::Vector3d(u(rng), u(rng), u(rng));
      std::vector<bool> active(p.size(), true);
      active[7] = false;
      grid.add(0.1 * k, p, active);
      for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::size_t j = i + 1; j < p.size(); ++j) {
          if (!active[i] || !active[j]) continue;
          const double d = (p[i] - p[j]).norm();
          if (d < best) {
            best = d;
            a = i;
            b = j;
            at = 0.1 * k;
          }
        }
      }
    }
    ASSERT_LT(best, SeparationTracker::kNearby);  // (400 in 64000 m^3: a close pair is certain)
    ASSERT_TRUE(grid.found());
    EXPECT_EQ(grid.min_separation(), best);
    EXPECT_EQ(grid.a(), a);
    EXPECT_EQ(grid.b(), b);
    EXPECT_EQ(grid.time(), at);
  }
}

TEST(SeparationTracker, FarApartLargeSwarmsReportNoPair) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 300; ++i) p.emplace_back(3.0 * i, 0, 1);
  SeparationTracker t;
  t.add(0.0, p, std::vector<bool>(p.size(), true));
  EXPECT_FALSE(t.found());
  // A small swarm measures every pair, however far.
  SeparationTracker small;
  small.add(0.0, {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(10, 0, 1)}, {true, true});
  EXPECT_DOUBLE_EQ(small.min_separation(), 10.0);
}
