// Setpoint sources: a trajectory gives, at time t, the desired position and its first three
// derivatives (velocity, acceleration, jerk) and the heading, so that the controllers can feed
// them forward. Pure math, no simulation state.
//
//   hold      p(t) = p0
//   line      from a to b in T, rest to rest, minimum jerk: s(u) = 10u^3 - 15u^4 + 6u^5, u = t/T
//   circle    c + r (cos th, sin th, 0),              th = 2 pi t / T + phi
//   helix     circle + (0, 0, climb * t)
//   lissajous c + (ax sin(w t + phi), ay sin(2 w t + 2 phi), az sin(w t + phi)),  w = 2 pi / T
//             (the figure eight: one turn of x, two of y)
//   path      piecewise polynomials through waypoints at given times, minimum jerk (degree 5) or
//             minimum snap (degree 7): at rest at both ends, continuous up to the 4th (6th)
//             derivative at interior waypoints, which is what makes the integral of the squared
//             jerk (snap) least for fixed times. The 6M (8M) coefficients of M segments solve one
//             square linear system (boundary, passage and continuity rows).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace dronesim::ctrl {

struct TrajectoryPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< m/s^2
  Eigen::Vector3d j = Eigen::Vector3d::Zero();  ///< m/s^3
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// The point at time t >= 0 from the trajectory's start.
  virtual TrajectoryPoint at(double t) const = 0;
  /// Length of one pass, s (a period for the periodic ones).
  virtual double duration() const = 0;
  /// Where one pass ends relative to where the next, repeated, pass begins: zero for the closed
  /// shapes and for those that jump back to their start; a helix's climb per turn, so that a
  /// looping helix climbs on instead of dropping back to its first turn.
  virtual Eigen::Vector3d advance_per_pass() const { return Eigen::Vector3d::Zero(); }
};

std::unique_ptr<Trajectory> make_hold(const Eigen::Vector3d& p);
std::unique_ptr<Trajectory> make_line(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double duration);
std::unique_ptr<Trajectory> make_circle(const Eigen::Vector3d& center, double radius, double period, double phase, double climb = 0.0);
std::unique_ptr<Trajectory> make_lissajous(const Eigen::Vector3d& center, const Eigen::Vector3d& amplitude, double period, double phase);
/// Waypoints at strictly increasing times (times[0] = 0); order 3 = minimum jerk, 4 = minimum snap.
/// Returns null when the system is singular (it is not for distinct increasing times).
std::unique_ptr<Trajectory> make_path(const std::vector<Eigen::Vector3d>& waypoints, const std::vector<double>& times, int order);

/// A trajectory started at t0 and, if `loop`, repeated (each pass shifted by advance_per_pass());
/// before t0 it holds its first point, after one pass (no loop) its last, at rest: a circle
/// without `loop` is flown once.
///
/// With ramp R > 0 it eases in from rest: the trajectory P is flown on a warped clock tau(t) whose
/// rate r = dtau/dt = s(t/R), s(u) = 10u^3 - 15u^4 + 6u^5, rises from 0 to 1 over the first R
/// seconds (tau = R (2.5u^4 - 3u^5 + u^6), then tau = t - R/2). By the chain rule, with r1 = dr/dt
/// and r2 = d2r/dt2:
///   v = P1 r,  a = P2 r^2 + P1 r1,  j = P3 r^3 + 3 P2 r r1 + P1 r2   (Pk: P's k-th derivative),
/// so velocity, acceleration and jerk all start at zero (a circle or figure eight no longer asks a
/// drone at rest for its full speed at once); after the ramp it runs at full speed, R/2 behind.
class TimedTrajectory {
 public:
  TimedTrajectory(std::shared_ptr<const Trajectory> trajectory, double t0, bool loop, double ramp = 0.0)
      : trajectory_(std::move(trajectory)), t0_(t0), loop_(loop), ramp_(ramp) {}
  TrajectoryPoint at(double t) const { return at(*trajectory_, t0_, loop_, ramp_, t); }
  /// The same, for a trajectory held elsewhere (the world's per-step call: no shared_ptr copy).
  static TrajectoryPoint at(const Trajectory& trajectory, double t0, bool loop, double ramp, double t);

 private:
  std::shared_ptr<const Trajectory> trajectory_;
  double t0_;
  bool loop_;
  double ramp_;
};

}  // namespace dronesim::ctrl
