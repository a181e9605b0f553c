// Swarm generation without YAML: layouts' slots, the start-overlap check, formation changes.
#include <gtest/gtest.h>

#include <algorithm>

#include <random>

#include <cmath>
#include <memory>

#include "engine/swarm.hpp"

using namespace dronesim;

TEST(Layout, GridLineCircleAndHelixPlaceTheirSlots) {
  LayoutDesc g;
  g.base = Eigen::Vector3d(1, 2, 3);
  g.spacing = 0.5;
  std::string why;
  // 5 drones on a grid: ceil(sqrt 5) = 3 columns, 2 rows, centred on the base
  const auto grid = layout_slots(g, 5, why);
  ASSERT_EQ(grid.size(), 5u);
  EXPECT_TRUE(why.empty());
  EXPECT_TRUE(grid[0].isApprox(Eigen::Vector3d(0.5, 1.75, 3)));
  EXPECT_TRUE(grid[4].isApprox(Eigen::Vector3d(1.0, 2.25, 3)));
  g.kind = LayoutDesc::Kind::line;
  const auto line = layout_slots(g, 3, why);
  EXPECT_TRUE(line[0].isApprox(Eigen::Vector3d(0.5, 2, 3)));
  EXPECT_TRUE(line[2].isApprox(Eigen::Vector3d(1.5, 2, 3)));
  // A circle of 8 with no radius: neighbours `spacing` apart along it would need 8 * 0.5 / (2 pi)
  // = 0.64 m, above the spacing, so that is the radius
  g.kind = LayoutDesc::Kind::circle;
  const auto circle = layout_slots(g, 8, why);
  const double r = 8 * 0.5 / (2 * M_PI);
  for (const auto& p : circle) EXPECT_NEAR((p - g.base).norm(), r, 1e-12);
  EXPECT_NEAR((circle[2] - g.base).normalized().dot(Eigen::Vector3d::UnitY()), 1.0, 1e-12);  // a quarter turn
  // A helix rises `rise` per drone, `per_turn` drones a turn
  g.kind = LayoutDesc::Kind::helix;
  g.radius = 2.0;
  g.rise = 0.1;
  g.per_turn = 4.0;
  const auto helix = layout_slots(g, 5, why);
  EXPECT_TRUE(helix[4].isApprox(g.base + Eigen::Vector3d(2, 0, 0.4), 1e-12));
}

TEST(Layout, RandomKeepsItsSpacingIsRepeatableAndSaysWhenTheBoxIsTooSmall) {
  LayoutDesc g;
  g.kind = LayoutDesc::Kind::random;
  g.box_min = Eigen::Vector3d(-5, -5, 0);
  g.box_max = Eigen::Vector3d(5, 5, 2);
  g.spacing = 1.0;
  g.seed = 7;
  std::string why;
  const auto a = layout_slots(g, 50, why), b = layout_slots(g, 50, why);
  ASSERT_EQ(a.size(), 50u);
  EXPECT_EQ(a, b);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE((a[i].array() >= g.box_min.array()).all() && (a[i].array() <= g.box_max.array()).all());
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((a[i] - a[j]).norm(), 1.0);
  }
  g.box_max = Eigen::Vector3d(-4, -4, 0.5);  // 1 x 1 x 0.5 m cannot hold 50 drones a metre apart
  EXPECT_TRUE(layout_slots(g, 50, why).empty());
  EXPECT_NE(why.find("too small for 50 drones"), std::string::npos) << why;
}

TEST(Layout, RandomSlotsFromTheCellGridAreTheAllPairsRulesSlots) {
  // GIVEN a crowded box about the origin (many draws refused), THEN the layout, which compares
  // each draw with the slots in neighbouring cells only, accepts exactly the draws that comparing
  // with every slot accepts (the rule written out here with the same random stream).
  LayoutDesc g;
  g.kind = LayoutDesc::Kind::random;
  g.box_min = Eigen::Vector3d(-6, -6, -1);
  g.box_max = Eigen::Vector3d(6, 6, 1);
  g.spacing = 0.9;
  g.seed = 11;
  std::string why;
  const auto slots = layout_slots(g, 300, why);
  ASSERT_EQ(slots.size(), 300u) << why;
  std::mt19937_64 rng(g.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> all_pairs;
  while (all_pairs.size() < 300) {
    const Eigen::Vector3d p = g.base + g.box_min + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(g.box_max - g.box_min);
    if (std::all_of(all_pairs.begin(), all_pairs.end(), [&](const Eigen::Vector3d& q) { return (p - q).norm() >= g.spacing; })) {
      all_pairs.push_back(p);
    }
  }
  EXPECT_EQ(slots, all_pairs);
}

TEST(Overlap, TheFirstDroneInsideAnEarlierOneIsFound) {
  auto model = std::make_shared<QuadrotorModel>();
  model->collision_half_extents = Eigen::Vector3d(0.1, 0.1, 0.05);
  std::vector<DroneDesc> drones(4);
  for (std::size_t i = 0; i < drones.size(); ++i) {
    drones[i].model = model;
    drones[i].init.p_W = Eigen::Vector3d(static_cast<double>(i), 0, 1);
  }
  EXPECT_FALSE(first_overlap(drones).has_value());
  drones[3].init.p_W = Eigen::Vector3d(1.15, 0.05, 1.02);  // inside drone 1's box (0.2 m wide)
  const auto hit = first_overlap(drones);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->first, 3u);
  EXPECT_EQ(hit->second, 1u);
  drones[3].init.p_W = Eigen::Vector3d(1.21, 0, 1);  // just clear of it in x
  EXPECT_FALSE(first_overlap(drones).has_value());
}

TEST(Formation, SlotsAreAssignedByLeastTotalDistanceAndAllArriveTogether) {
  // Two drones swapping sides would cross; the assignment keeps each on its own side.
  std::vector<Eigen::Vector3d> slots = {{-1, 0, 1}, {1, 0, 1}};
  const std::vector<Eigen::Vector3d> next = {{1.2, 0, 1}, {-1.2, 0, 1}};
  const std::vector<EventDesc> events = formation_change({4, 9}, slots, next, 2.0, 2000, 3.0);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].drone, 4);
  EXPECT_EQ(events[1].drone, 9);
  EXPECT_EQ(slots[0], next[1]);
  EXPECT_EQ(slots[1], next[0]);
  for (const EventDesc& ev : events) {
    EXPECT_EQ(ev.kind, EventDesc::Kind::trajectory);
    EXPECT_EQ(ev.tick, 2000);
    ASSERT_TRUE(ev.trajectory);
    EXPECT_DOUBLE_EQ(ev.trajectory->start, 2.0);
    EXPECT_NEAR(ev.trajectory->shape->duration(), 3.0, 1e-12);
  }
}
