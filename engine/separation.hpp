// What a swarm run shows: the closest two drones came, when, and which; filled at the log rate.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace dronesim {

/// The minimum distance between the centres of two drones over a run. Up to kBruteForce drones
/// every pair is measured; beyond, pairs closer than kNearby m are found on a uniform grid
/// (linear time), so a wider gap reads as "no pair within kNearby m".
class SeparationTracker {
 public:
  static constexpr std::size_t kBruteForce = 256;
  static constexpr double kNearby = 2.0;  ///< m

  /// Positions of all drones at time t; `active[i]` false leaves drone i out (crashed).
  void add(double t, const std::vector<Eigen::Vector3d>& p, const std::vector<bool>& active);

  bool found() const { return std::isfinite(min_); }
  double min_separation() const { return min_; }  ///< m (infinity when none was found)
  std::size_t a() const { return a_; }
  std::size_t b() const { return b_; }
  double time() const { return t_; }
  /// The closest pair at the last add (infinity when none was within reach of the search).
  double last() const { return last_; }

 private:
  void consider(double t, std::size_t i, std::size_t j, double d);
  double min_ = std::numeric_limits<double>::infinity();
  std::size_t a_ = 0, b_ = 0;
  double t_ = 0.0;
  double last_ = std::numeric_limits<double>::infinity();
};

}  // namespace dronesim
