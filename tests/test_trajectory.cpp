// Trajectories against closed forms, their own derivatives (central differences), and the
// conditions that define minimum jerk and minimum snap paths.
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/trajectory.hpp"

using namespace dronesim::ctrl;

namespace {

/// Velocity, acceleration and jerk agree with central differences of the level below.
void expect_consistent(const Trajectory& tr, double t, double tol) {
  const double h = 1e-5;
  const TrajectoryPoint a = tr.at(t - h), b = tr.at(t + h), q = tr.at(t);
  EXPECT_LT(((b.p - a.p) / (2 * h) - q.v).norm(), tol) << "v at t = " << t;
  EXPECT_LT(((b.v - a.v) / (2 * h) - q.a).norm(), tol) << "a at t = " << t;
  EXPECT_LT(((b.a - a.a) / (2 * h) - q.j).norm(), 10 * tol) << "j at t = " << t;
}

}  // namespace

TEST(Trajectory, LineIsMinimumJerkRestToRest) {
  const Eigen::Vector3d a(0, 0, 1), b(3, 0, 1);
  const auto line = make_line(a, b, 2.0);
  EXPECT_LT((line->at(0.0).p - a).norm(), 1e-12);
  EXPECT_LT((line->at(2.0).p - b).norm(), 1e-12);
  EXPECT_LT(line->at(0.0).v.norm() + line->at(2.0).v.norm() + line->at(0.0).a.norm() + line->at(2.0).a.norm(), 1e-12);
  // Peak speed of the quintic, at the middle: 15/8 of the mean speed.
  EXPECT_NEAR(line->at(1.0).v.x(), 15.0 / 8.0 * 3.0 / 2.0, 1e-12);
  for (double t : {0.3, 1.0, 1.7}) expect_consistent(*line, t, 1e-5);
}

TEST(Trajectory, CircleHasItsRadiusSpeedAndCentripetalAcceleration) {
  const double r = 1.5, T = 8.0, w = 2 * M_PI / T;
  const Eigen::Vector3d c(1, 2, 2);
  const auto circle = make_circle(c, r, T, 0.3);
  for (double t : {0.0, 1.1, 5.0}) {
    const TrajectoryPoint q = circle->at(t);
    EXPECT_NEAR((q.p - c).norm(), r, 1e-12);
    EXPECT_NEAR(q.v.norm(), r * w, 1e-12);
    EXPECT_NEAR(q.a.norm(), r * w * w, 1e-12);
    EXPECT_LT((q.a + w * w * (q.p - c)).norm(), 1e-12);  // pointing at the centre
    EXPECT_NEAR(q.j.norm(), r * w * w * w, 1e-12);
    expect_consistent(*circle, t + 0.5, 1e-5);
  }
  EXPECT_NEAR(circle->at(0.0).p.x(), c.x() + r * std::cos(0.3), 1e-12);
  // A helix climbs at its rate on the same circle.
  const auto helix = make_circle(c, r, T, 0.0, 0.25);
  EXPECT_NEAR(helix->at(4.0).p.z() - helix->at(0.0).p.z(), 1.0, 1e-12);
  EXPECT_NEAR(helix->at(4.0).v.z(), 0.25, 1e-12);
}

TEST(Trajectory, LissajousIsAFigureEight) {
  const auto f8 = make_lissajous(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(2, 1, 0), 10.0, 0.0);
  // y turns twice while x turns once: back through the centre at half the period.
  EXPECT_LT((f8->at(5.0).p - Eigen::Vector3d(0, 0, 2)).norm(), 1e-9);
  EXPECT_NEAR(f8->at(2.5).p.x(), 2.0, 1e-12);
  EXPECT_NEAR(f8->at(2.5).p.y(), 0.0, 1e-12);
  for (double t : {0.7, 3.3, 8.1}) expect_consistent(*f8, t, 1e-4);
}

TEST(Trajectory, MinimumJerkPathOfOneSegmentIsTheLine) {
  const Eigen::Vector3d a(0, 0, 1), b(2, -1, 3);
  const auto path = make_path({a, b}, {0.0, 2.5}, 3);
  ASSERT_TRUE(path);
  const auto line = make_line(a, b, 2.5);
  for (double t : {0.0, 0.4, 1.25, 2.1, 2.5}) {
    EXPECT_LT((path->at(t).p - line->at(t).p).norm(), 1e-9) << t;
    EXPECT_LT((path->at(t).v - line->at(t).v).norm(), 1e-9) << t;
    EXPECT_LT((path->at(t).j - line->at(t).j).norm(), 1e-8) << t;
  }
}

TEST(Trajectory, ALongPathIsSolvedSparseAndStillPassesEveryWaypointSmoothly) {
  // 5000 waypoints (40,000 unknowns: a dense solve would need 12.8 GB), uneven times.
  std::vector<Eigen::Vector3d> w;
  std::vector<double> times;
  for (int i = 0; i < 5000; ++i) {
    w.emplace_back(std::sin(0.37 * i), std::cos(0.21 * i), 1.0 + 0.1 * (i % 3));
    times.push_back(i == 0 ? 0.0 : times.back() + 0.4 + 0.3 * ((i * 7) % 5) / 4.0);
  }
  const auto path = make_path(w, times, 4);
  ASSERT_TRUE(path);
  double worst = 0.0, jump = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    worst = std::max(worst, (path->at(times[i]).p - w[i]).norm());
    if (i == 0 || i + 1 == w.size()) continue;
    const TrajectoryPoint l = path->at(times[i] - 1e-7), r = path->at(times[i] + 1e-7);
    jump = std::max(jump, (l.v - r.v).norm() + (l.a - r.a).norm());
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(jump, 1e-4);
  EXPECT_LT(path->at(times.back()).v.norm(), 1e-8);
}

TEST(Trajectory, MinimumSnapPathPassesItsWaypointsSmoothlyAndStartsAndEndsAtRest) {
  const std::vector<Eigen::Vector3d> w{{0, 0, 1}, {1, 1, 1.5}, {2, 0, 2}, {1, -1, 1.5}, {0, 0, 1}};
  const std::vector<double> times{0.0, 1.5, 3.5, 5.0, 7.0};
  const auto path = make_path(w, times, 4);
  ASSERT_TRUE(path);
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_LT((path->at(times[i]).p - w[i]).norm(), 1e-9) << i;
  for (double t : {0.0, 7.0}) {
    const TrajectoryPoint q = path->at(t);
    EXPECT_LT(q.v.norm() + q.a.norm() + q.j.norm(), 1e-8) << t;
  }
  // Across each interior waypoint p, v, a and j are continuous (the conditions go to the 6th).
  for (std::size_t i = 1; i + 1 < w.size(); ++i) {
    const TrajectoryPoint l = path->at(times[i] - 1e-7), r = path->at(times[i] + 1e-7);
    EXPECT_LT((l.v - r.v).norm(), 1e-5) << i;
    EXPECT_LT((l.a - r.a).norm(), 1e-5) << i;
    EXPECT_LT((l.j - r.j).norm(), 1e-4) << i;
  }
  for (double t : {0.9, 2.2, 4.4, 6.3}) expect_consistent(*path, t, 1e-4);
  // Minimum snap: any smooth perturbation that keeps the constraints raises the integral of
  // |snap|^2. Snap is the derivative of jerk; compare against the path plus a bump that vanishes
  // with its derivatives at every waypoint.
  const auto cost = [&](double eps) {
    double J = 0.0;
    const double dt = 1e-3;
    for (double t = dt; t < 7.0 - dt; t += dt) {
      const double bump_snap = eps * [&] {
        // d^4/dt^4 of sin^8(pi t / 1.5) on the first segment, by central differences.
        const auto f = [](double s) { return (s > 0 && s < 1.5) ? std::pow(std::sin(M_PI * s / 1.5), 8) : 0.0; };
        const double h = 1e-2;
        return (f(t + 2 * h) - 4 * f(t + h) + 6 * f(t) - 4 * f(t - h) + f(t - 2 * h)) / std::pow(h, 4);
      }();
      const double snap = (path->at(t + 1e-4).j.x() - path->at(t - 1e-4).j.x()) / 2e-4 + bump_snap;
      J += snap * snap * dt;
    }
    return J;
  };
  const double J0 = cost(0.0);
  EXPECT_LT(J0, cost(0.05));
  EXPECT_LT(J0, cost(-0.05));
}

TEST(Trajectory, TimedTrajectoryHoldsBeforeItsStartAndLoops) {
  const TimedTrajectory timed(make_circle(Eigen::Vector3d(0, 0, 2), 1.0, 4.0, 0.0), 10.0, true);
  EXPECT_LT((timed.at(3.0).p - Eigen::Vector3d(1, 0, 2)).norm(), 1e-12);
  EXPECT_LT(timed.at(3.0).v.norm(), 1e-12);
  EXPECT_LT((timed.at(15.0).p - timed.at(11.0).p).norm(), 1e-9);
}

TEST(Trajectory, WithoutLoopAPeriodicShapeIsFlownOnceThenHeld) {
  // GIVEN a 1 m circle of period 4 s from t0 = 10 s, not looping
  const TimedTrajectory once(make_circle(Eigen::Vector3d(0, 0, 2), 1.0, 4.0, 0.0), 10.0, false);
  // THEN it flies during its one pass and, from its end on, holds its first point at rest
  EXPECT_GT(once.at(13.9).v.norm(), 1.5);
  for (const double t : {14.0, 15.0, 17.0, 100.0}) {
    const TrajectoryPoint q = once.at(t);
    EXPECT_LT((q.p - Eigen::Vector3d(1, 0, 2)).norm(), 1e-12) << t;
    EXPECT_EQ(q.v.norm() + q.a.norm() + q.j.norm(), 0.0) << t;
  }
}

TEST(Trajectory, ALoopingHelixClimbsOnAcrossItsTurns) {
  // GIVEN a helix climbing 0.25 m/s on a 4 s turn, looping from t0 = 0
  const TimedTrajectory coil(make_circle(Eigen::Vector3d(0, 0, 2), 1.0, 4.0, 0.0, 0.25), 0.0, true);
  // THEN a repeated turn starts where the last one ended (no drop back to z = 2), still climbing
  for (const double t : {4.0, 8.0, 40.0}) {
    EXPECT_LT((coil.at(t - 1e-9).p - coil.at(t + 1e-9).p).norm(), 1e-6) << t;
    EXPECT_NEAR(coil.at(t).p.z(), 2.0 + 0.25 * t, 1e-9) << t;
    EXPECT_NEAR(coil.at(t).v.z(), 0.25, 1e-12) << t;
  }
}

TEST(Trajectory, RampEasesInFromRestWithConsistentDerivatives) {
  // GIVEN a 1 m circle of period 4 s (full speed pi/2 m/s) started at t0 = 1 s with a 2 s ramp
  const auto circle = std::shared_ptr<const Trajectory>(make_circle(Eigen::Vector3d(0, 0, 2), 1.0, 4.0, 0.0));
  const TimedTrajectory ramped(circle, 1.0, true, 2.0);
  // THEN it starts where the circle starts, at rest: no velocity, acceleration or jerk
  const TrajectoryPoint q0 = ramped.at(1.0);
  EXPECT_LT((q0.p - Eigen::Vector3d(1, 0, 2)).norm(), 1e-12);
  EXPECT_LT(q0.v.norm() + q0.a.norm() + q0.j.norm(), 1e-12);
  // and each derivative is the time derivative of the one before (central differences), inside
  // the ramp and after it
  const double h = 1e-5;
  for (double t : {1.3, 1.9, 2.5, 2.99, 3.01, 4.2}) {
    const TrajectoryPoint a = ramped.at(t - h), b = ramped.at(t + h), q = ramped.at(t);
    EXPECT_LT(((b.p - a.p) / (2 * h) - q.v).norm(), 1e-6) << t;
    EXPECT_LT(((b.v - a.v) / (2 * h) - q.a).norm(), 1e-5) << t;
    EXPECT_LT(((b.a - a.a) / (2 * h) - q.j).norm(), 1e-4) << t;
  }
  // after the ramp it flies the circle at full speed, one second (R/2) behind the unramped one
  const TimedTrajectory plain(circle, 1.0, true);
  EXPECT_NEAR(ramped.at(3.5).v.norm(), M_PI / 2, 1e-9);
  EXPECT_LT((ramped.at(5.0).p - plain.at(4.0).p).norm(), 1e-9);
  // while the speed rises monotonically through the ramp
  double last = 0.0;
  for (double t = 1.05; t < 3.0; t += 0.05) {
    const double speed = ramped.at(t).v.norm();
    EXPECT_GT(speed, last) << t;
    last = speed;
  }
}
