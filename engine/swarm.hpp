// Swarm generation, apart from reading YAML: the slots of a group's layout, the check that no
// two drones start inside one another, and a formation change (slots assigned by least total
// distance, each drone on a minimum-jerk line to its new slot). engine/scene.cpp reads the keys
// and reports errors at their place in the file; this unit only computes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "engine/scene.hpp"

namespace dronesim {

/// A group layout (scenes/README.md, `groups`), its keys read.
struct LayoutDesc {
  enum class Kind { grid, line, circle, helix, random, points };
  Kind kind = Kind::grid;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();  ///< `center` plus `altitude` up, m
  double spacing = 1.0;                            ///< m between neighbours (random: at least)
  std::optional<double> radius;                    ///< circle, helix; default: neighbours `spacing` apart along it
  double rise = 0.0;                               ///< helix: m per drone
  std::optional<double> per_turn;                  ///< helix: drones per turn (circle: all of them)
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Zero();  ///< random, about base
  std::uint64_t seed = 0;                                                                ///< random
  std::vector<Eigen::Vector3d> points;                                                   ///< points, about base
};

/// The layout's `count` slots, in order. A random layout samples uniformly in its box, keeping
/// `spacing` (rejection sampling with its own seed, so the same scene gives the same slots); when
/// the box is too small it returns nothing and `why` says so. Points give as many as they are.
std::vector<Eigen::Vector3d> layout_slots(const LayoutDesc& layout, std::size_t count, std::string& why);

/// Among the first `count` drones (all of them by default), the first (in order) whose level
/// collision box intersects an earlier drone's, with that earlier one: (i, j), j < i. Linear time (a cell grid as wide as the largest box). Start
/// positions must be within about 1e15 box widths of the origin.
std::optional<std::pair<std::size_t, std::size_t>> first_overlap(const std::vector<DroneDesc>& drones,
                                                                 std::size_t count = static_cast<std::size_t>(-1));

/// A formation change of a group at time t (tick): each member's slot in `slots` (where it is,
/// by the scene's script) is assigned one of `next` by least total distance (the Hungarian
/// algorithm, O(n^3)), and gets a trajectory event: a minimum-jerk line there over `transit` s,
/// all arriving together. `slots` becomes the new slots.
std::vector<EventDesc> formation_change(const std::vector<int>& members, std::vector<Eigen::Vector3d>& slots,
                                        const std::vector<Eigen::Vector3d>& next, double t, long tick, double transit);

}  // namespace dronesim
