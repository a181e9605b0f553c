// Step-response and tracking metrics from a sampled time series.
// A "step" runs from y0 (the value when the reference changed) to the reference r; the response
// is normalised s(t) = (y(t) - y0) / (r - y0), so 1 means "arrived".
//   overshoot_pct   = 100 * max(0, max_t s(t) - 1)
//   rise_time_s     = t(s first >= 0.9) - t(s first >= 0.1)
//   settling_time_s = time from the step until |y - r| stays within the band for good
//                     (band = 2 % of |r - y0|, or band_abs when there is no step)
//   steady_state_error = |r - mean(y over the last 10 % of samples)|
// Unavailable values are NaN (written as null in JSON).
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace dronesim::ctrl {

struct StepMetrics {
  double overshoot_pct = 0.0;
  double rise_time_s = 0.0;
  double settling_time_s = 0.0;
  double steady_state_error = 0.0;
};

struct TrackingMetrics {
  double final_error = 0.0;  ///< |p - p_ref| at the last sample, m
  double rms_error = 0.0;    ///< over all samples, m
  double max_error = 0.0;    ///< over all samples, m
};

/// Scalar step response; t and y have equal length (>= 2), t[0] is the step time.
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double y0, double r,
                         double band_abs = 0.02);

/// 3-D step: projects p(t) - p0 on the direction of r - p0. With no step (|r - p0| < 1 mm) the
/// overshoot and rise time are NaN and settling uses |p - r| against band_abs.
StepMetrics step_metrics_3d(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
                            const Eigen::Vector3d& p0, const Eigen::Vector3d& r, double band_abs = 0.02);

TrackingMetrics tracking_metrics(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& p_ref);

}  // namespace dronesim::ctrl
