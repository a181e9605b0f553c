// Downwash between drones: a drone below another feels its wake as a downward force. The
// empirical model of gym-pybullet-drones (BaseAviary._downwash; Panerati et al., "Learning to
// Fly", IROS 2021), fitted on Crazyflies: for a drone at vertical distance dz > 0 below another
// and horizontal offset r,
//   F = -alpha exp(-r^2 / (2 beta^2)) e_z,  alpha = k1 (R / 4 dz)^2,  beta = k2 dz + k3,
// with R the upper drone's prop radius and (k1, k2, k3) = (2267.18, 0.16, -0.11) for the cf2x.
// Here F is also scaled by the upper drone's thrust over its hover thrust (a stopped rotor makes
// no wake) and capped at that thrust. Pairs are found through a uniform grid of horizontal cells
// as wide as the model's reach (4 |beta| at max_height), so the cost is O(N) at fixed density.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace dronesim {

struct DownwashDesc {
  bool enabled = false;
  Eigen::Vector3d coefficients = Eigen::Vector3d(2267.18, 0.16, -0.11);  ///< k1 (N), k2 (1), k3 (m)
  double max_height = 5.0;  ///< m: wakes further below are left out (cf2x: alpha < 1 % of its weight)
};

/// One drone as the downwash model sees it.
struct WakeSource {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< m
  double prop_radius = 0.0;                       ///< m
  double thrust = 0.0;                            ///< current total thrust, N
  double hover_thrust = 1.0;                      ///< m g, N
  bool active = true;                             ///< in the world and not crashed
};

class Downwash {
 public:
  explicit Downwash(const DownwashDesc& desc);
  /// The force on each drone (world frame, N), from every drone above it within reach.
  void forces(const std::vector<WakeSource>& drones, std::vector<Eigen::Vector3d>& out);
  /// The force of one wake: upper source on a point dz below and r to the side (no grid).
  Eigen::Vector3d pair_force(const WakeSource& upper, double dz, double r) const;
  double reach() const { return reach_; }

 private:
  DownwashDesc desc_;
  double reach_;  ///< horizontal cut-off and cell size, m
  /// A drone's grid cell and index. Sorted by (cell, index), so each cell's drones form one run
  /// in index order; kept from step to step, when drones have moved little, so that re-sorting
  /// is an insertion sort over a nearly sorted list (linear) rather than a full sort.
  struct Entry {
    long long cell;
    std::size_t index;
    bool operator<(const Entry& o) const { return cell != o.cell ? cell < o.cell : index < o.index; }
  };
  std::vector<Entry> sorted_;
};

}  // namespace dronesim
