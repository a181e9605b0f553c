// Step-response metrics against signals whose metrics are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/metrics.hpp"

using namespace dronesim::ctrl;

namespace {
// Second-order underdamped unit step: y = 1 - e^{-zeta wn t} (cos wd t + zeta/sqrt(1-zeta^2) sin wd t).
std::vector<double> second_order(const std::vector<double>& t, double zeta, double wn) {
  std::vector<double> y;
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  for (double s : t) {
    y.push_back(1 - std::exp(-zeta * wn * s) * (std::cos(wd * s) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * s)));
  }
  return y;
}
std::vector<double> times(double dt, double T) {
  std::vector<double> t;
  for (int i = 0; i * dt <= T + 1e-12; ++i) t.push_back(i * dt);
  return t;
}
}  // namespace

TEST(StepMetrics, SecondOrderOvershootMatchesTheFormula) {
  const auto t = times(1e-4, 20.0);
  const double zeta = 0.3, wn = 2.0;
  const StepMetrics m = step_metrics(t, second_order(t, zeta, wn), 0.0, 1.0);
  // Mp = exp(-pi zeta / sqrt(1 - zeta^2)).
  EXPECT_NEAR(m.overshoot_pct, 100.0 * std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 0.01);
  EXPECT_NEAR(m.steady_state_error, 0.0, 1e-3);
  // The 2 % settling time is near the classic 4 / (zeta wn) estimate.
  EXPECT_GT(m.settling_time_s, 0.5 * 4.0 / (zeta * wn));
  EXPECT_LT(m.settling_time_s, 1.5 * 4.0 / (zeta * wn));
}

TEST(StepMetrics, FirstOrderRiseTimeIsTauLn9) {
  const auto t = times(1e-4, 10.0);
  std::vector<double> y;
  const double tau = 0.5;
  for (double s : t) y.push_back(2.0 + 3.0 * (1 - std::exp(-s / tau)));  // from 2 to 5
  const StepMetrics m = step_metrics(t, y, 2.0, 5.0);
  EXPECT_NEAR(m.rise_time_s, tau * std::log(9.0), 1e-3);
  EXPECT_NEAR(m.overshoot_pct, 0.0, 1e-12);
  EXPECT_NEAR(m.settling_time_s, tau * std::log(50.0), 1e-3);  // |e| = 0.02 * 3
}

TEST(StepMetrics, SteadyStateErrorOfAnOffsetResponse) {
  const auto t = times(1e-3, 10.0);
  std::vector<double> y;
  for (double s : t) y.push_back(0.9 * (1 - std::exp(-s)));  // settles 0.1 short
  const StepMetrics m = step_metrics(t, y, 0.0, 1.0);
  EXPECT_NEAR(m.steady_state_error, 0.1, 1e-3);
  EXPECT_TRUE(std::isnan(m.settling_time_s));  // never inside 2 %
}

TEST(StepMetrics3d, ProjectsOnTheStepDirection) {
  const auto t = times(1e-3, 10.0);
  std::vector<Eigen::Vector3d> p;
  const Eigen::Vector3d p0(1, 1, 1), r(1, 4, 5);  // |r - p0| = 5
  const auto y = second_order(t, 0.5, 3.0);
  for (double s : y) p.push_back(p0 + s * (r - p0));
  const StepMetrics m = step_metrics_3d(t, p, p0, r);
  EXPECT_NEAR(m.overshoot_pct, 100.0 * std::exp(-M_PI * 0.5 / std::sqrt(0.75)), 0.05);
}

TEST(TrackingMetrics, RmsAndMax) {
  const std::vector<Eigen::Vector3d> p{{0, 0, 0}, {3, 4, 0}, {0, 0, 1}};
  const std::vector<Eigen::Vector3d> ref(3, Eigen::Vector3d::Zero());
  const TrackingMetrics m = tracking_metrics(p, ref);
  EXPECT_DOUBLE_EQ(m.max_error, 5.0);
  EXPECT_NEAR(m.rms_error, std::sqrt((0 + 25 + 1) / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.final_error, 1.0);
}
