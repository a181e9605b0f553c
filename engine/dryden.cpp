#include "engine/dryden.hpp"

#include <algorithm>
#include <cmath>

namespace dronesim {

DrydenScales dryden_scales(double w20, double height) {
  constexpr double kFoot = 0.3048;
  const double h = std::clamp(height / kFoot, 10.0, 1000.0);  // ft
  const double k = 0.177 + 0.000823 * h;
  DrydenScales s;
  s.L_w = h * kFoot;
  s.L_u = s.L_v = h / std::pow(k, 1.2) * kFoot;
  s.sigma_w = 0.1 * w20;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(k, 0.4);
  return s;
}

namespace {

/// The split second-order filter's output, unit variance when its stages are stationary.
double second_order(double x1, double x2) { return (std::sqrt(3.0) * x1 + (1.0 - std::sqrt(3.0)) * x2) / std::sqrt(2.0); }

}  // namespace

Eigen::Vector3d DrydenGust::step(const DrydenScales& s, double airspeed, double dt, const Eigen::Vector3d& n) {
  const double V = std::max(airspeed, kMinAirspeed);
  const auto ar1 = [&](double& x, double L, double noise) {
    const double a = std::exp(-dt * V / L);
    x = a * x + std::sqrt(1.0 - a * a) * noise;
    return a;
  };
  ar1(u_, s.L_u, n[0]);
  // The second stage follows the first (held over the step) with the same lag.
  const double av = ar1(v1_, s.L_v, n[1]);
  v2_ = av * v2_ + (1.0 - av) * v1_;
  const double aw = ar1(w1_, s.L_w, n[2]);
  w2_ = aw * w2_ + (1.0 - aw) * w1_;
  return value(s);
}

void DrydenGust::start(const Eigen::Matrix<double, 5, 1>& n) {
  // The stationary joint law of the two stages: x1 ~ N(0, 1), Var x2 = E[x1 x2] = 1/2 (both the
  // integral of the first stage's spectrum 1 / (pi (1 + u^2)) against 1 / (1 + u^2)), so
  // x2 = x1 / 2 + N(0, 1/4).
  u_ = n[0];
  const double c = 0.5, var2 = 0.5;
  const double m = std::sqrt(var2 - c * c);
  v1_ = n[1];
  v2_ = c * v1_ + m * n[2];
  w1_ = n[3];
  w2_ = c * w1_ + m * n[4];
}

Eigen::Vector3d DrydenGust::value(const DrydenScales& s) const {
  return {s.sigma_u * u_, s.sigma_v * second_order(v1_, v2_), s.sigma_w * second_order(w1_, w2_)};
}

Eigen::Matrix3d gust_frame(const Eigen::Vector3d& mean_wind) {
  Eigen::Vector3d u(mean_wind.x(), mean_wind.y(), 0.0);
  u = u.norm() > 1e-6 ? u.normalized() : Eigen::Vector3d::UnitX();
  Eigen::Matrix3d R;
  R.col(0) = u;
  R.col(1) = Eigen::Vector3d::UnitZ().cross(u);
  R.col(2) = Eigen::Vector3d::UnitZ();
  return R;
}

}  // namespace dronesim
