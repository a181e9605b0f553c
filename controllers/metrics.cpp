#include "controllers/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dronesim::ctrl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Time from t[0] after which err(i) <= band holds to the end; NaN if it never settles.
template <class ErrorAt>
double settling_time(const std::vector<double>& t, double band, ErrorAt err) {
  std::size_t last_out = t.size();  // index of the last sample outside the band
  for (std::size_t i = t.size(); i-- > 0;) {
    if (err(i) > band) {
      last_out = i;
      break;
    }
  }
  if (last_out == t.size()) return 0.0;
  if (last_out + 1 >= t.size()) return kNaN;
  return t[last_out + 1] - t[0];
}

std::size_t tail_start(std::size_t n) { return n - std::max<std::size_t>(1, n / 10); }

/// |r - mean of p over the last 10 % of samples|.
double tail_error_3d(const std::vector<Eigen::Vector3d>& p, std::size_t n, const Eigen::Vector3d& r) {
  Eigen::Vector3d tail = Eigen::Vector3d::Zero();
  for (std::size_t i = tail_start(n); i < n; ++i) tail += p[i];
  return (tail / static_cast<double>(n - tail_start(n)) - r).norm();
}

}  // namespace

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double y0, double r,
                         double band_abs) {
  StepMetrics m;
  const std::size_t n = std::min(t.size(), y.size());
  if (n < 2) return {kNaN, kNaN, kNaN, kNaN};
  const double step = r - y0;
  double tail = 0.0;
  for (std::size_t i = tail_start(n); i < n; ++i) tail += y[i];
  tail /= static_cast<double>(n - tail_start(n));
  m.steady_state_error = std::abs(r - tail);

  if (std::abs(step) < 1e-3) {
    m.overshoot_pct = m.rise_time_s = kNaN;
    m.settling_time_s = settling_time(t, band_abs, [&](std::size_t i) { return std::abs(y[i] - r); });
    return m;
  }
  double peak = -std::numeric_limits<double>::infinity();
  double t10 = kNaN, t90 = kNaN;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = (y[i] - y0) / step;
    peak = std::max(peak, s);
    if (std::isnan(t10) && s >= 0.1) t10 = t[i];
    if (std::isnan(t90) && s >= 0.9) t90 = t[i];
  }
  m.overshoot_pct = 100.0 * std::max(0.0, peak - 1.0);
  m.rise_time_s = t90 - t10;
  const double band = 0.02 * std::abs(step);
  m.settling_time_s = settling_time(t, band, [&](std::size_t i) { return std::abs(y[i] - r); });
  return m;
}

StepMetrics step_metrics_3d(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
                            const Eigen::Vector3d& p0, const Eigen::Vector3d& r, double band_abs) {
  const Eigen::Vector3d d = r - p0;
  const double len = d.norm();
  const std::size_t n = std::min(t.size(), p.size());
  if (n < 2) return {kNaN, kNaN, kNaN, kNaN};
  if (len < 1e-3) {
    StepMetrics m;
    m.overshoot_pct = m.rise_time_s = kNaN;
    m.settling_time_s = settling_time(t, band_abs, [&](std::size_t i) { return (p[i] - r).norm(); });
    m.steady_state_error = tail_error_3d(p, n, r);
    return m;
  }
  const Eigen::Vector3d u = d / len;
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) y[i] = (p[i] - p0).dot(u);
  StepMetrics m = step_metrics(t, y, 0.0, len, band_abs);
  // Settling and steady-state error count the whole 3-D error, not just its projection.
  const double band = 0.02 * len;
  m.settling_time_s = settling_time(t, band, [&](std::size_t i) { return (p[i] - r).norm(); });
  m.steady_state_error = tail_error_3d(p, n, r);
  return m;
}

TrackingMetrics tracking_metrics(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& p_ref) {
  TrackingMetrics m;
  const std::size_t n = std::min(p.size(), p_ref.size());
  if (n == 0) return {kNaN, kNaN, kNaN};
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (p[i] - p_ref[i]).norm();
    sum_sq += e * e;
    m.max_error = std::max(m.max_error, e);
  }
  m.rms_error = std::sqrt(sum_sq / static_cast<double>(n));
  m.final_error = (p[n - 1] - p_ref[n - 1]).norm();
  return m;
}

}  // namespace dronesim::ctrl
