// Step-response and tracking metrics from a sampled time series.
// A "step" runs from y0 (the value when the reference changed) to the reference r; the response
// is normalised s(t) = (y(t) - y0) / (r - y0), so 1 means "arrived".
//   overshoot_pct   = 100 * max(0, max_t s(t) - 1)
//   rise_time_s     = t(s first >= 0.9) - t(s first >= 0.1)
//   settling_time_s = time from the step until |y - r| stays within the band for good
//                     (band = 2 % of |r - y0|, or band_abs when there is no step)
//   steady_state_error = |r - mean(y over the last 10 % of samples)|
// Unavailable values are NaN (written as null in JSON).
// MetricsAccumulator computes them one sample at a time in bounded memory (a run of any length
// costs a drone about 100 kB at most); the vector functions below are loops over it.
#pragma once

#include <cstddef>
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
StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double y0, double r, double band_abs = 0.02);

/// 3-D step: projects p(t) - p0 on the direction of r - p0. With no step (|r - p0| < 1 mm) the
/// overshoot and rise time are NaN and settling uses |p - r| against band_abs.
StepMetrics step_metrics_3d(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3d& p0,
                            const Eigen::Vector3d& r, double band_abs = 0.02);

TrackingMetrics tracking_metrics(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& p_ref);

/// Tracking metrics over every sample, and step metrics of the current step: a sample whose
/// reference differs from the previous one starts a new step from p0.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(double band_abs = 0.02) : band_abs_(band_abs) {}

  /// One sample. p0 is where the current step began (the position when the reference last
  /// changed); it is read only when `ref` starts a new step.
  void add(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& ref, const Eigen::Vector3d& p0);
  /// Starts a new step at the next sample even if its reference is unchanged.
  void restart_step() { step_n_ = 0; }

  TrackingMetrics tracking() const;
  StepMetrics step() const;
  std::size_t samples() const { return n_; }
  const Eigen::Vector3d& last_position() const { return last_p_; }

 private:
  /// Sums of consecutive samples of equal size (block_): while there are at most kBlocks
  /// samples each block is one sample and the tail mean is exact; past that, neighbours merge
  /// and the oldest block the "last 10 %" reaches counts in proportion to the samples it needs.
  static constexpr std::size_t kBlocks = 2048;
  void add_to_tail(const Eigen::Vector3d& p);
  Eigen::Vector3d tail_mean() const;

  double band_abs_;
  // Tracking, over all samples.
  std::size_t n_ = 0;
  double sum_sq_ = 0.0, max_error_ = 0.0, final_error_ = 0.0;
  Eigen::Vector3d last_p_ = Eigen::Vector3d::Zero();
  // The current step.
  std::size_t step_n_ = 0;
  double t0_ = 0.0;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero(), r_ = Eigen::Vector3d::Zero(), u_ = Eigen::Vector3d::Zero();
  double len_ = 0.0, band_ = 0.0, peak_ = 0.0, t10_ = 0.0, t90_ = 0.0;
  bool outside_ = false;  ///< the last sample was outside the band
  bool ever_outside_ = false;
  double settled_at_ = 0.0;  ///< time of the first sample back inside after the last one out
  std::vector<Eigen::Vector3d> block_sums_;
  std::vector<std::size_t> block_counts_;
  std::size_t block_ = 1;
};

}  // namespace dronesim::ctrl
