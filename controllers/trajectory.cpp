#include "controllers/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

namespace dronesim::ctrl {
namespace {

class Hold final : public Trajectory {
 public:
  explicit Hold(const Eigen::Vector3d& p) { pt_.p = p; }
  TrajectoryPoint at(double) const override { return pt_; }
  double duration() const override { return 0.0; }

 private:
  TrajectoryPoint pt_;
};

class Line final : public Trajectory {
 public:
  Line(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double T) : a_(a), d_(b - a), T_(T) {}
  TrajectoryPoint at(double t) const override {
    const double u = std::clamp(t / T_, 0.0, 1.0);
    const double u2 = u * u, u3 = u2 * u;
    // Minimum jerk, rest to rest: s = 10u^3 - 15u^4 + 6u^5 and its derivatives in t.
    const double s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
    const double ds = 30.0 * u2 * (1.0 - 2.0 * u + u2) / T_;
    const double dds = 60.0 * u * (1.0 - 3.0 * u + 2.0 * u2) / (T_ * T_);
    const double ddds = 60.0 * (1.0 - 6.0 * u + 6.0 * u2) / (T_ * T_ * T_);
    TrajectoryPoint q;
    q.p = a_ + s * d_;
    if (t >= 0.0 && t <= T_) {
      q.v = ds * d_;
      q.a = dds * d_;
      q.j = ddds * d_;
    }
    return q;
  }
  double duration() const override { return T_; }

 private:
  Eigen::Vector3d a_, d_;
  double T_;
};

/// Sum of A_k sin(f_k w t + f_k phi) per axis, with its derivatives: circle, helix, Lissajous.
class Harmonic final : public Trajectory {
 public:
  struct Term {
    Eigen::Vector3d amplitude;  ///< per axis
    double freq;                ///< multiple of the base frequency
    double shift;               ///< added to the angle, rad (pi/2 turns sin into cos)
  };
  Harmonic(const Eigen::Vector3d& center, std::vector<Term> terms, double period, double phase, const Eigen::Vector3d& drift)
      : c_(center), terms_(std::move(terms)), T_(period), w_(2.0 * M_PI / period), phase_(phase), drift_(drift) {}
  TrajectoryPoint at(double t) const override {
    TrajectoryPoint q;
    q.p = c_ + drift_ * t;
    q.v = drift_;
    for (const Term& k : terms_) {
      const double th = k.freq * (w_ * t + phase_) + k.shift;
      const double f = k.freq * w_;
      q.p += k.amplitude * std::sin(th);
      q.v += k.amplitude * (f * std::cos(th));
      q.a += k.amplitude * (-f * f * std::sin(th));
      q.j += k.amplitude * (-f * f * f * std::cos(th));
    }
    return q;
  }
  double duration() const override { return T_; }
  Eigen::Vector3d advance_per_pass() const override { return drift_ * T_; }

 private:
  Eigen::Vector3d c_;
  std::vector<Term> terms_;
  double T_, w_, phase_;
  Eigen::Vector3d drift_;
};

/// d^m/du^m of u^k at u.
double power_derivative(int k, int m, double u) {
  if (m > k) return 0.0;
  double c = 1.0;
  for (int i = 0; i < m; ++i) c *= static_cast<double>(k - i);
  return c * std::pow(u, k - m);
}

class Path final : public Trajectory {
 public:
  Path(std::vector<double> times, std::vector<Eigen::MatrixXd> coeffs) : times_(std::move(times)), c_(std::move(coeffs)) {}
  TrajectoryPoint at(double t) const override {
    const double tc = std::clamp(t, 0.0, times_.back());
    const auto it = std::upper_bound(times_.begin(), times_.end(), tc);
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(std::max<long>(0, it - times_.begin() - 1)), c_.size() - 1);
    const double T = times_[i + 1] - times_[i];
    const double u = (tc - times_[i]) / T;
    const Eigen::MatrixXd& C = c_[i];  // degree+1 rows, 3 columns
    TrajectoryPoint q;
    Eigen::Vector3d* out[] = {&q.p, &q.v, &q.a, &q.j};
    for (int m = 0; m < 4; ++m) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      for (int k = m; k < C.rows(); ++k) d += power_derivative(k, m, u) * C.row(k).transpose();
      *out[m] = d / std::pow(T, m);
    }
    if (t > times_.back()) q.v = q.a = q.j = Eigen::Vector3d::Zero();
    return q;
  }
  double duration() const override { return times_.back(); }

 private:
  std::vector<double> times_;
  std::vector<Eigen::MatrixXd> c_;
};

}  // namespace

std::unique_ptr<Trajectory> make_hold(const Eigen::Vector3d& p) { return std::make_unique<Hold>(p); }

std::unique_ptr<Trajectory> make_line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double duration) {
  return std::make_unique<Line>(from, to, duration);
}

std::unique_ptr<Trajectory> make_circle(const Eigen::Vector3d& center, double radius, double period, double phase, double climb) {
  // (r cos th, r sin th): sin shifted by pi/2 in x.
  std::vector<Harmonic::Term> terms{{Eigen::Vector3d(radius, 0, 0), 1.0, M_PI / 2}, {Eigen::Vector3d(0, radius, 0), 1.0, 0.0}};
  return std::make_unique<Harmonic>(center, std::move(terms), period, phase, Eigen::Vector3d(0, 0, climb));
}

std::unique_ptr<Trajectory> make_lissajous(const Eigen::Vector3d& center, const Eigen::Vector3d& amplitude, double period, double phase) {
  std::vector<Harmonic::Term> terms{{Eigen::Vector3d(amplitude.x(), 0, amplitude.z()), 1.0, 0.0},
                                    {Eigen::Vector3d(0, amplitude.y(), 0), 2.0, 0.0}};
  return std::make_unique<Harmonic>(center, std::move(terms), period, phase, Eigen::Vector3d::Zero());
}

std::unique_ptr<Trajectory> make_path(const std::vector<Eigen::Vector3d>& w, const std::vector<double>& times, int order) {
  const int M = static_cast<int>(w.size()) - 1;  // segments
  if (M < 1 || times.size() != w.size() || (order != 3 && order != 4)) return nullptr;
  const int D = 2 * order;  // coefficients per segment
  // The system is banded: each row touches one segment's coefficients, or two neighbours' (the
  // continuity rows), so it is assembled sparse and solved by sparse LU: time and memory linear
  // in the waypoints (a dense solve was cubic: 300 waypoints took 20 s, 2000 ran out of memory).
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<std::size_t>(M) * static_cast<std::size_t>(D) * static_cast<std::size_t>(2 * D));
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(D * M, 3);
  int row = 0;
  const auto T = [&](int i) { return times[i + 1] - times[i]; };
  // Derivative m of segment i at u, in time units, into row r (coefficient sign s).
  const auto put = [&](int r, int i, int m, double u, double s) {
    for (int k = 0; k < D; ++k) {
      const double v = s * power_derivative(k, m, u) / std::pow(T(i), m);
      if (v != 0.0) entries.emplace_back(r, i * D + k, v);
    }
  };
  // At rest at both ends: position, then derivatives 1 .. order-1 zero.
  for (int m = 0; m < order; ++m) {
    put(row, 0, m, 0.0, 1.0);
    if (m == 0) b.row(row) = w[0].transpose();
    ++row;
    put(row, M - 1, m, 1.0, 1.0);
    if (m == 0) b.row(row) = w[M].transpose();
    ++row;
  }
  for (int i = 1; i < M; ++i) {
    // Through the waypoint from both sides, and continuous up to derivative D - 2.
    put(row, i - 1, 0, 1.0, 1.0);
    b.row(row++) = w[i].transpose();
    put(row, i, 0, 0.0, 1.0);
    b.row(row++) = w[i].transpose();
    for (int m = 1; m <= D - 2; ++m) {
      put(row, i - 1, m, 1.0, 1.0);
      put(row, i, m, 0.0, -1.0);
      ++row;
    }
  }
  Eigen::SparseMatrix<double> A(D * M, D * M);
  A.setFromTriplets(entries.begin(), entries.end());  // (entries at one place are summed)
  A.makeCompressed();
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) return nullptr;
  const Eigen::MatrixXd x = lu.solve(b);
  // Singular or nearly so (no such path): the solution does not solve the system.
  if (lu.info() != Eigen::Success || !x.allFinite() || (A * x - b).norm() > 1e-6 * (1.0 + b.norm())) return nullptr;
  std::vector<Eigen::MatrixXd> coeffs;
  for (int i = 0; i < M; ++i) coeffs.push_back(x.middleRows(i * D, D));
  return std::make_unique<Path>(times, std::move(coeffs));
}

TrajectoryPoint TimedTrajectory::at(const Trajectory& trajectory, double t0, bool loop, double ramp, double t) {
  const double s = t - t0;
  if (s < 0.0) {
    TrajectoryPoint q = trajectory.at(0.0);
    q.v = q.a = q.j = Eigen::Vector3d::Zero();
    return q;
  }
  // The trajectory at its own time tau: repeated when it loops, else held after one pass.
  const double T = trajectory.duration();
  const auto on_clock = [&](double tau) {
    if (T <= 0.0) return trajectory.at(tau);
    if (!loop) {
      if (tau < T) return trajectory.at(tau);
      TrajectoryPoint end = trajectory.at(T);
      end.v = end.a = end.j = Eigen::Vector3d::Zero();
      return end;
    }
    const double passes = std::floor(tau / T);
    TrajectoryPoint q = trajectory.at(std::fmod(tau, T));
    q.p += passes * trajectory.advance_per_pass();
    return q;
  };
  if (s >= ramp) return on_clock(s - 0.5 * ramp);  // past the ramp, or none (ramp 0)
  // Inside the ramp: the warped clock tau, its rate r and the rate's two derivatives (header).
  const double u = s / ramp, u2 = u * u, u3 = u2 * u;
  const double tau = ramp * u2 * u2 * (2.5 - 3.0 * u + u2);
  const double r = u3 * (10.0 - 15.0 * u + 6.0 * u2);
  const double r1 = u2 * (30.0 - 60.0 * u + 30.0 * u2) / ramp;
  const double r2 = u * (60.0 - 180.0 * u + 120.0 * u2) / (ramp * ramp);
  const TrajectoryPoint b = on_clock(tau);
  TrajectoryPoint q;
  q.p = b.p;
  q.v = b.v * r;
  q.a = b.a * r * r + b.v * r1;
  q.j = b.j * r * r * r + 3.0 * b.a * r * r1 + b.v * r2;
  return q;
}

}  // namespace dronesim::ctrl
