#include "engine/downwash.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace dronesim {
namespace {

long long cell_key(long long ix, long long iy) { return (ix << 32) ^ (iy & 0xffffffffLL); }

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
  // Sort drone indices by cell (then index): each cell's drones form one run of `order_`.
  keys_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    keys_[i] = cell_key(static_cast<long long>(std::floor(drones[i].p_W.x() / reach_)),
                        static_cast<long long>(std::floor(drones[i].p_W.y() / reach_)));
  }
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), std::size_t{0});
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return keys_[a] != keys_[b] ? keys_[a] < keys_[b] : a < b; });
  const auto run_of = [&](long long key) {
    const auto lo = std::lower_bound(order_.begin(), order_.end(), key, [&](std::size_t i, long long k) { return keys_[i] < k; });
    auto hi = lo;
    while (hi != order_.end() && keys_[*hi] == key) ++hi;
    return std::make_pair(lo, hi);
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!drones[i].active) continue;
    const Eigen::Vector3d& p = drones[i].p_W;
    const auto ix = static_cast<long long>(std::floor(p.x() / reach_));
    const auto iy = static_cast<long long>(std::floor(p.y() / reach_));
    // The 3 x 3 cells around: every source within `reach` horizontally is in one of them. Cells
    // are visited in a fixed order and sources by index, so the sum is the same on every run.
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        const auto [lo, hi] = run_of(cell_key(ix + dx, iy + dy));
        for (auto it = lo; it != hi; ++it) {
          const std::size_t j = *it;
          if (j == i) continue;
          const double dz = drones[j].p_W.z() - p.z();
          if (dz <= 0.0) continue;
          out[i] += pair_force(drones[j], dz, (drones[j].p_W - p).head<2>().norm());
        }
      }
    }
  }
}

}  // namespace dronesim
