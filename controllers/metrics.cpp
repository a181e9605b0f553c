#include "controllers/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dronesim::ctrl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void MetricsAccumulator::add(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& ref, const Eigen::Vector3d& p0) {
  const double e = (p - ref).norm();
  ++n_;
  sum_sq_ += e * e;
  max_error_ = std::max(max_error_, e);
  final_error_ = e;
  last_p_ = p;

  if (step_n_ == 0 || ref != r_) {
    step_n_ = 0;
    t0_ = t;
    p0_ = p0;
    r_ = ref;
    len_ = (r_ - p0_).norm();
    u_ = len_ >= 1e-3 ? Eigen::Vector3d((r_ - p0_) / len_) : Eigen::Vector3d::Zero();
    band_ = len_ >= 1e-3 ? 0.02 * len_ : band_abs_;
    peak_ = -std::numeric_limits<double>::infinity();
    t10_ = t90_ = kNaN;
    outside_ = ever_outside_ = false;
    settled_at_ = t;
    block_sums_.clear();
    block_counts_.clear();
    block_ = 1;
  }
  ++step_n_;
  if (len_ >= 1e-3) {
    const double s = (p - p0_).dot(u_) / len_;
    peak_ = std::max(peak_, s);
    if (std::isnan(t10_) && s >= 0.1) t10_ = t;
    if (std::isnan(t90_) && s >= 0.9) t90_ = t;
  }
  // Settling: the time of the first sample inside the band after the last one outside it.
  if (e > band_) {
    outside_ = ever_outside_ = true;
  } else if (outside_) {
    outside_ = false;
    settled_at_ = t;
  }
  add_to_tail(p);
}

void MetricsAccumulator::add_to_tail(const Eigen::Vector3d& p) {
  if (block_counts_.empty() || block_counts_.back() == block_) {
    if (block_counts_.size() == kBlocks) {
      // Merge neighbours: half as many blocks, twice the size.
      for (std::size_t i = 0; i < kBlocks / 2; ++i) {
        block_sums_[i] = block_sums_[2 * i] + block_sums_[2 * i + 1];
        block_counts_[i] = block_counts_[2 * i] + block_counts_[2 * i + 1];
      }
      block_sums_.resize(kBlocks / 2);
      block_counts_.resize(kBlocks / 2);
      block_ *= 2;
    }
    if (block_counts_.empty() || block_counts_.back() == block_) {
      block_sums_.push_back(Eigen::Vector3d::Zero());
      block_counts_.push_back(0);
    }
  }
  block_sums_.back() += p;
  ++block_counts_.back();
}

Eigen::Vector3d MetricsAccumulator::tail_mean() const {
  // The last max(1, n / 10) samples; of the oldest block it reaches, the share it needs (exact
  // while blocks are single samples).
  const std::size_t want = std::max<std::size_t>(1, step_n_ / 10);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t got = 0;
  for (std::size_t i = block_counts_.size(); i-- > 0 && got < want;) {
    const std::size_t take = std::min(block_counts_[i], want - got);
    sum += block_sums_[i] * (static_cast<double>(take) / static_cast<double>(block_counts_[i]));
    got += take;
  }
  return sum / static_cast<double>(got);
}

TrackingMetrics MetricsAccumulator::tracking() const {
  if (n_ == 0) return {kNaN, kNaN, kNaN};
  return {final_error_, std::sqrt(sum_sq_ / static_cast<double>(n_)), max_error_};
}

StepMetrics MetricsAccumulator::step() const {
  if (step_n_ < 2) return {kNaN, kNaN, kNaN, kNaN};
  StepMetrics m;
  if (len_ >= 1e-3) {
    m.overshoot_pct = 100.0 * std::max(0.0, peak_ - 1.0);
    m.rise_time_s = t90_ - t10_;
  } else {
    m.overshoot_pct = m.rise_time_s = kNaN;
  }
  m.settling_time_s = outside_ ? kNaN : (ever_outside_ ? settled_at_ - t0_ : 0.0);
  m.steady_state_error = (tail_mean() - r_).norm();
  return m;
}

StepMetrics step_metrics(const std::vector<double>& t, const std::vector<double>& y, double y0, double r, double band_abs) {
  // A scalar step is a 3-D step along x.
  std::vector<Eigen::Vector3d> p(std::min(t.size(), y.size()));
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = Eigen::Vector3d(y[i], 0.0, 0.0);
  return step_metrics_3d(t, p, Eigen::Vector3d(y0, 0.0, 0.0), Eigen::Vector3d(r, 0.0, 0.0), band_abs);
}

StepMetrics step_metrics_3d(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3d& p0,
                            const Eigen::Vector3d& r, double band_abs) {
  MetricsAccumulator acc(band_abs);
  for (std::size_t i = 0; i < std::min(t.size(), p.size()); ++i) acc.add(t[i], p[i], r, p0);
  return acc.step();
}

TrackingMetrics tracking_metrics(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& p_ref) {
  MetricsAccumulator acc;
  for (std::size_t i = 0; i < std::min(p.size(), p_ref.size()); ++i) {
    // Each sample its own step: only the tracking part is read.
    acc.add(0.0, p[i], p_ref[i], p[i]);
  }
  return acc.tracking();
}

}  // namespace dronesim::ctrl
