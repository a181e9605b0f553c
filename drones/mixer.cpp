#include "drones/mixer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dronesim {

Mixer::Mixer(const Eigen::Matrix<double, 3, 4>& positions_B, const Eigen::Vector4d& spins, double c_f, double c_d, double w_min,
             double w_max)
    : u_min_(w_min * std::abs(w_min)), u_max_(w_max * std::abs(w_max)) {
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = positions_B.col(i);
    F_.col(i) << c_f, c_f * r.y(), -c_f * r.x(), spins[i] * c_d;
  }
  F_inv_ = F_.inverse();
  thrust_dir_ = F_inv_.col(0);
}

Eigen::Vector4d Mixer::speeds_from_u(const Eigen::Vector4d& u) {
  Eigen::Vector4d w;
  for (int i = 0; i < 4; ++i) w[i] = std::copysign(std::sqrt(std::abs(u[i])), u[i]);
  return w;
}

// The interval of thrust shifts delta (in N) for which u + delta * thrust_dir fits the limits.
bool Mixer::thrust_window(const Eigen::Vector4d& u, double& lo, double& hi) const {
  lo = -std::numeric_limits<double>::infinity();
  hi = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    const double d = thrust_dir_[i];
    if (std::abs(d) < 1e-300) {
      if (u[i] < u_min_ || u[i] > u_max_) return false;
      continue;
    }
    double a = (u_min_ - u[i]) / d, b = (u_max_ - u[i]) / d;
    if (a > b) std::swap(a, b);
    lo = std::max(lo, a);
    hi = std::min(hi, b);
  }
  return lo <= hi;
}

Allocation Mixer::allocate(const Eigen::Vector4d& wrench) const {
  Allocation out;
  // The common case: the exact inverse already fits every rotor.
  const Eigen::Vector4d exact = F_inv_ * wrench;
  if ((exact.array() >= u_min_).all() && (exact.array() <= u_max_).all()) {
    out.u = exact;
    out.w_cmd = speeds_from_u(exact);
    out.achieved = wrench;
    return out;
  }
  const Eigen::Vector4d u_thrust = thrust_dir_ * wrench[0];
  const Eigen::Vector4d u_rp = F_inv_.col(1) * wrench[1] + F_inv_.col(2) * wrench[2];
  const Eigen::Vector4d u_yaw = F_inv_.col(3) * wrench[3];

  // 1. Roll/pitch: keep all of it if some thrust shift can carry it.
  double lo = 0.0, hi = 0.0;
  double rp_scale = 1.0;
  if (!thrust_window(u_thrust + u_rp, lo, hi)) {
    double feasible = 0.0, infeasible = 1.0;
    for (int it = 0; it < 40; ++it) {
      const double mid = 0.5 * (feasible + infeasible);
      (thrust_window(u_thrust + mid * u_rp, lo, hi) ? feasible : infeasible) = mid;
    }
    rp_scale = feasible;
    thrust_window(u_thrust + rp_scale * u_rp, lo, hi);
    out.saturated = true;
  }
  Eigen::Vector4d u = u_thrust + rp_scale * u_rp;

  // 2. Collective thrust: the smallest shift that fits (zero when it already fits).
  const double shift = std::clamp(0.0, lo, hi);
  if (shift != 0.0) out.saturated = true;
  u += shift * thrust_dir_;

  // 3. Yaw: the largest fraction of the request that still fits.
  double yaw_scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    const double y = u_yaw[i];
    if (y > 0.0) yaw_scale = std::min(yaw_scale, std::max(0.0, (u_max_ - u[i]) / y));
    if (y < 0.0) yaw_scale = std::min(yaw_scale, std::max(0.0, (u_min_ - u[i]) / y));
  }
  if (yaw_scale < 1.0) out.saturated = true;
  u += yaw_scale * u_yaw;

  // Guard against round-off at the limits.
  out.u = u.cwiseMax(u_min_).cwiseMin(u_max_);
  out.w_cmd = speeds_from_u(out.u);
  out.achieved = F_ * out.u;
  return out;
}

}  // namespace dronesim
