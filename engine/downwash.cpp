#include "engine/downwash.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dronesim {
namespace {

/// Cells ordered by x then y, and within one x column by y: the three cells (ix, iy - 1 .. iy + 1)
/// are one stretch of the sorted list. (Cell indices are clamped to 32 bits: 2e9 cells.)
long long cell_key(long long ix, long long iy) {
  constexpr long long kHalf = 1LL << 31;
  return (std::clamp(ix, -kHalf, kHalf - 1) << 32) + (std::clamp(iy, -kHalf, kHalf - 1) + kHalf);
}

}  // namespace

Downwash::Downwash(const DownwashDesc& desc) : desc_(desc) {
  const Eigen::Vector3d& k = desc.coefficients;
  // |beta| is largest at one end of (0, max_height]; 4 beta leaves exp(-8) = 3e-4 of the force.
  reach_ = 4.0 * std::max(std::abs(k[2]), std::abs(k[1] * desc.max_height + k[2]));
  reach_ = std::max(reach_, 1e-3);
}

Eigen::Vector3d Downwash::pair_force(const WakeSource& up, double dz, double r) const {
  if (!up.active || dz <= 0.0 || dz > desc_.max_height || r > reach_) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d& k = desc_.coefficients;
  const double alpha = k[0] * std::pow(up.prop_radius / (4.0 * dz), 2);
  const double beta = k[1] * dz + k[2];
  const double scale = std::clamp(up.thrust / up.hover_thrust, 0.0, 2.0);
  // The fitted width passes through zero at one height (k2 dz + k3 = 0; 0.69 m for the Crazyflie
  // fit): there the wake is a line, and directly under it 0 / 0 would give NaN.
  if (beta == 0.0) return Eigen::Vector3d::Zero();
  const double f = std::min(alpha * std::exp(-0.5 * r * r / (beta * beta)) * scale, up.thrust);
  return Eigen::Vector3d(0.0, 0.0, -f);
}

void Downwash::forces(const std::vector<WakeSource>& drones, std::vector<Eigen::Vector3d>& out) {
  const std::size_t n = drones.size();
  out.assign(n, Eigen::Vector3d::Zero());
  const auto cell_of = [&](const Eigen::Vector3d& p) {
    return std::make_pair(static_cast<long long>(std::floor(p.x() / reach_)), static_cast<long long>(std::floor(p.y() / reach_)));
  };
  const auto key_of = [&](std::size_t i) {
    const auto [ix, iy] = cell_of(drones[i].p_W);
    return cell_key(ix, iy);
  };
  if (sorted_.size() != n) {
    sorted_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sorted_[i] = {key_of(i), i};
    std::sort(sorted_.begin(), sorted_.end());
  } else {
    for (Entry& e : sorted_) e.cell = key_of(e.index);
    // Insertion sort: linear when few drones changed cells since the last step; past a budget
    // of moves (after a reset, say) a full sort finishes it. Either gives the one sorted order.
    std::size_t moves = 0;
    for (std::size_t k = 1; k < n && moves <= 8 * n; ++k) {
      const Entry e = sorted_[k];
      std::size_t j = k;
      for (; j > 0 && e < sorted_[j - 1]; --j, ++moves) sorted_[j] = sorted_[j - 1];
      sorted_[j] = e;
    }
    if (moves > 8 * n) std::sort(sorted_.begin(), sorted_.end());
  }
  // A drone at or above the highest one has no wake above it.
  double top = -std::numeric_limits<double>::infinity();
  for (const WakeSource& d : drones) {
    if (d.active) top = std::max(top, d.p_W.z());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!drones[i].active || drones[i].p_W.z() >= top) continue;
    const Eigen::Vector3d& p = drones[i].p_W;
    const auto [ix, iy] = cell_of(p);
    // The 3 x 3 cells around: every source within `reach` horizontally is in one of them. Cells
    // are visited in a fixed order (x, then y) and each cell's sources by index, so the sum is
    // the same on every run; a column's three cells are one stretch of the sorted list.
    for (long long dx = -1; dx <= 1; ++dx) {
      const long long last = cell_key(ix + dx, iy + 1);
      auto it = std::lower_bound(sorted_.begin(), sorted_.end(), Entry{cell_key(ix + dx, iy - 1), 0});
      for (; it != sorted_.end() && it->cell <= last; ++it) {
        const std::size_t j = it->index;
        if (j == i) continue;
        const double dz = drones[j].p_W.z() - p.z();
        if (dz <= 0.0) continue;
        out[i] += pair_force(drones[j], dz, (drones[j].p_W - p).head<2>().norm());
      }
    }
  }
}

}  // namespace dronesim
