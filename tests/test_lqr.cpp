// Riccati solver, hover linearisation, eigenvalue analysis, and the lesson's state-space and
// LQR examples recomputed (closed forms derived in the comments, not copied from the lesson).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controllers/analysis.hpp"
#include "controllers/care.hpp"
#include "controllers/lqr.hpp"

using namespace dronesim::ctrl;

namespace {
Eigen::MatrixXd M(std::initializer_list<std::initializer_list<double>> rows) {
  Eigen::MatrixXd m(rows.size(), rows.begin()->size());
  int i = 0;
  for (const auto& r : rows) {
    int j = 0;
    for (double v : r) m(i, j++) = v;
    ++i;
  }
  return m;
}

VehicleParams seed_vehicle() {
  VehicleParams v;
  v.mass = 1.0;
  v.J = Eigen::Vector3d(0.01, 0.01, 0.018).asDiagonal();
  v.drag = Eigen::Vector3d(0.1, 0.1, 0.1);
  v.max_thrust = 25.6;
  return v;
}
}  // namespace

TEST(Care, ScalarClosedForm) {
  // a p + p a - p^2 b^2 / r + q = 0  =>  p = r (a + sqrt(a^2 + b^2 q / r)) / b^2
  for (double a : {-1.0, 0.0, 2.0}) {
    const double b = 1.5, q = 3.0, r = 0.5;
    const CareSolution s = solve_care(M({{a}}), M({{b}}), M({{q}}), M({{r}}));
    ASSERT_TRUE(s.ok);
    const double p = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    EXPECT_NEAR(s.P(0, 0), p, 1e-12 * p);
    EXPECT_NEAR(s.K(0, 0), b * p / r, 1e-12 * p);
  }
}

TEST(Care, DoubleIntegratorWithIdentityWeights) {
  // A = [[0,1],[0,0]], B = [0;1], Q = I, R = 1: p12^2 = 1, p22^2 = 2 p12 + 1 = 3,
  // p11 = p12 p22: P = [[sqrt3, 1], [1, sqrt3]], K = [1, sqrt3].
  const CareSolution s = solve_care(M({{0, 1}, {0, 0}}), M({{0}, {1}}), Eigen::MatrixXd::Identity(2, 2), M({{1}}));
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR((s.P - M({{std::sqrt(3.0), 1}, {1, std::sqrt(3.0)}})).norm(), 0.0, 1e-12);
  EXPECT_NEAR((s.K - M({{1, std::sqrt(3.0)}})).norm(), 0.0, 1e-12);
}

TEST(Care, RandomStabilizableSystemsUpToTwelveStates) {
  std::mt19937 rng(2026);
  std::normal_distribution<double> n;
  for (int size = 1; size <= 12; ++size) {
    for (int rep = 0; rep < 5; ++rep) {
      const int m = 1 + (rep % 4);
      Eigen::MatrixXd A(size, size), B(size, m), Lq(size, size), Lr(m, m);
      for (int i = 0; i < A.size(); ++i) A.data()[i] = n(rng);
      for (int i = 0; i < B.size(); ++i) B.data()[i] = n(rng);
      for (int i = 0; i < Lq.size(); ++i) Lq.data()[i] = n(rng);
      for (int i = 0; i < Lr.size(); ++i) Lr.data()[i] = n(rng);
      const Eigen::MatrixXd Q = Lq * Lq.transpose() + 1e-3 * Eigen::MatrixXd::Identity(size, size);
      const Eigen::MatrixXd R = Lr * Lr.transpose() + Eigen::MatrixXd::Identity(m, m);
      const CareSolution s = solve_care(A, B, Q, R);
      ASSERT_TRUE(s.ok) << "n = " << size << ", m = " << m << ", residual " << s.residual;
      // Backward error: the residual against the size of the equation's terms. Random single-input
      // systems can be nearly uncontrollable (|P| up to 1e9), so an absolute bound would not do.
      EXPECT_LT(care_residual(A, B, Q, R, s.P, true), 1e-9);
      EXPECT_LT((s.P - s.P.transpose()).norm(), 1e-12 * s.P.norm());
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.P).eigenvalues().minCoeff(), 0.0);
      EXPECT_LT(spectral_abscissa(A - B * s.K), 0.0);
      // and the gain is the one of that P: K = R^-1 B^T P
      const Eigen::MatrixXd K = R.llt().solve(B.transpose() * s.P);
      EXPECT_LT((s.K - K).norm(), 1e-9 * (1.0 + K.norm())) << "n = " << size << ", m = " << m;
    }
  }
}

TEST(Care, LyapunovSolution) {
  const Eigen::MatrixXd A = M({{-1, 2}, {0, -3}});
  const Eigen::MatrixXd C = M({{2, 1}, {1, 4}});
  const Eigen::MatrixXd X = solve_lyapunov(A, C);
  EXPECT_NEAR((A.transpose() * X + X * A + C).norm(), 0.0, 1e-12);
}

// The lesson's scalar LQR: A = 0, B = 1, Q = R = 1. ARE: -P^2 + 1 = 0 -> P = K = 1.
// From x0 = 1 with u = -k x: x = e^{-kt}, J = int (1 + k^2) e^{-2kt} dt = (1 + k^2) / (2k):
// k = 0.5 -> 1.25, k = 1 -> 1, k = 3 -> 10/6 = 1.667 (the lesson's table labels these as
// 1-second costs; they are the infinite-horizon ones).
TEST(LessonExamples, ScalarLqrAndItsCostTable) {
  const CareSolution s = solve_care(M({{0}}), M({{1}}), M({{1}}), M({{1}}));
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.K(0, 0), 1.0, 1e-12);
  for (double k : {0.5, 1.0, 3.0}) {
    const double J = lqr_cost(M({{0}}), M({{1}}), M({{1}}), M({{1}}), M({{k}}), Eigen::VectorXd::Ones(1));
    EXPECT_NEAR(J, (1 + k * k) / (2 * k), 1e-12) << k;
    EXPECT_GE(J, 1.0 - 1e-12);  // the optimum is the least
  }
  EXPECT_NEAR(std::exp(-0.5), 0.61, 0.005);
  EXPECT_NEAR(std::exp(-3.0), 0.05, 0.005);
}

// Altitude axis: A = [[0,1],[0,-b]], B = [0;1], Q = diag(10,1), R = 1, b = 0.1.
// (1,1): p12^2 = 10; (2,2): p22^2 + 2 b p22 - 2 p12 - 1 = 0 -> p22 = -b + sqrt(b^2 + 2 sqrt10 + 1).
// K = [p12, p22] = [3.162, 2.608] (the lesson prints [3.16, 4.63]; its second gain is wrong).
TEST(LessonExamples, AltitudeAxisLqr) {
  const double b = 0.1;
  const CareSolution s = solve_care(M({{0, 1}, {0, -b}}), M({{0}, {1}}), M({{10, 0}, {0, 1}}), M({{1}}));
  ASSERT_TRUE(s.ok);
  EXPECT_NEAR(s.K(0, 0), std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(s.K(0, 1), -b + std::sqrt(b * b + 2 * std::sqrt(10.0) + 1), 1e-12);
  EXPECT_NEAR(s.K(0, 1), 2.608, 1e-3);
}

TEST(LessonExamples, MassSpringAndScalarFeedbackEigenvalues) {
  // k = 4, b = 0: lambda^2 + 4 = 0 -> +-2j, marginal (undamped oscillation).
  const EigenReport undamped = analyse_eigenvalues(M({{0, 1}, {-4, 0}}));
  EXPECT_EQ(undamped.stability, Stability::marginally_stable);
  EXPECT_NEAR(std::abs(undamped.eigenvalues[0] - std::complex<double>(0, -2)), 0.0, 1e-9);
  // k = 4, b = 4: lambda^2 + 4 lambda + 4 = (lambda + 2)^2: a double root at -2 (critically
  // damped, which the lesson calls overdamped).
  const EigenReport damped = analyse_eigenvalues(M({{0, 1}, {-4, -4}}));
  EXPECT_EQ(damped.stability, Stability::asymptotically_stable);
  for (const auto& l : damped.eigenvalues) EXPECT_NEAR(std::abs(l - std::complex<double>(-2, 0)), 0.0, 1e-6);
  // a = 2 unstable; with k = 5 the pole is 2 - 5 = -3, time constant 1/3 s, x(1) = e^-3.
  EXPECT_EQ(analyse_eigenvalues(M({{2}})).stability, Stability::unstable);
  const EigenReport fed_back = analyse_eigenvalues(M({{2}}) - M({{1}}) * M({{5}}));
  EXPECT_NEAR(fed_back.eigenvalues[0].real(), -3.0, 1e-12);
}

TEST(Eigenvalues, DoubleIntegratorIsUnstableNotMarginal) {
  EXPECT_EQ(analyse_eigenvalues(M({{0, 1}, {0, 0}})).stability, Stability::unstable);
  EXPECT_EQ(analyse_eigenvalues(M({{0, 0}, {0, 0}})).stability, Stability::marginally_stable);
}

TEST(Linearization, AnalyticMatchesFiniteDifferences) {
  for (const VehicleParams& v : {seed_vehicle(), [] {
                                   VehicleParams c;
                                   c.mass = 0.03;
                                   c.J = Eigen::Vector3d(1.43e-5, 1.43e-5, 2.89e-5).asDiagonal();
                                   c.drag = Eigen::Vector3d(6.6e-3, 6.6e-3, 7.4e-3);
                                   return c;
                                 }()}) {
    const Linearization lin = hover_linearization(v);
    const Eigen::MatrixXd A =
        numerical_jacobian([&](const Eigen::VectorXd& x) -> Eigen::VectorXd { return quad_dynamics(x, lin.u0, v); }, Vector12::Zero());
    const Eigen::MatrixXd B =
        numerical_jacobian([&](const Eigen::VectorXd& u) -> Eigen::VectorXd { return quad_dynamics(Vector12::Zero(), u, v); }, lin.u0);
    EXPECT_LT((A - lin.A).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, lin.A.cwiseAbs().maxCoeff()));
    EXPECT_LT((B - lin.B).cwiseAbs().maxCoeff(), 1e-6 * lin.B.cwiseAbs().maxCoeff());
    // Hover is an equilibrium.
    EXPECT_LT(quad_dynamics(Vector12::Zero(), lin.u0, v).norm(), 1e-12);
  }
}

TEST(Linearization, HoverIsUnstableThroughJordanChainsNotRightHalfPlane) {
  const EigenReport r = analyse_eigenvalues(hover_linearization(seed_vehicle()).A);
  EXPECT_EQ(r.stability, Stability::unstable);
  for (const auto& l : r.eigenvalues) EXPECT_LE(l.real(), 1e-12);
}

TEST(HoverLqr, StabilisesTheLinearisation) {
  LqrSettings s;
  const LqrDesign d = design_hover_lqr(seed_vehicle(), s);
  ASSERT_TRUE(d.care.ok);
  EXPECT_FALSE(d.motor_states);
  EXPECT_LT(spectral_abscissa(d.plant.A - d.plant.B * d.K), 0.0);
  // Yaw decouples: K maps yaw error only to tau_z.
  EXPECT_NEAR(d.K(0, 8), 0.0, 1e-9);
  EXPECT_GT(d.K(3, 8), 0.0);
}

TEST(HoverLqr, WithMotorLagTheDesignCarriesTheWrenchStates) {
  VehicleParams v = seed_vehicle();
  v.motor_tau = 0.02;
  const LqrDesign d = design_hover_lqr(v, LqrSettings{});
  ASSERT_TRUE(d.care.ok);
  ASSERT_TRUE(d.motor_states);
  EXPECT_EQ(d.K.cols(), 16);
  EXPECT_LT(spectral_abscissa(d.A - d.B * d.K), 0.0);
  // The 12-state part of the augmented model is the rigid-body linearisation.
  EXPECT_EQ((d.A.topLeftCorner(12, 12) - Eigen::MatrixXd(d.plant.A)).norm(), 0.0);
}

namespace {

/// Cascaded gains about the seed quad's (assets/drones/seed_quad.yaml; z's ki doubled here).
ControllerConfig seed_cascaded() {
  ControllerConfig c;
  c.position.kp = {12, 12, 12};
  c.position.ki = {1.5, 1.5, 8};
  c.position.kd = {6, 6, 6};
  c.attitude_gains.k_R = {2.25, 2.25, 1.15};
  c.attitude_gains.k_w = {0.24, 0.24, 0.23};
  return c;
}

}  // namespace

TEST(CascadedClosedLoop, DefaultGainsAreStableAndAWildIntegratorIsNot) {
  ControllerConfig c = seed_cascaded();
  const VehicleParams v = seed_vehicle();
  const EigenReport ok = analyse_eigenvalues(cascaded_closed_loop(c, v));
  EXPECT_EQ(ok.stability, Stability::asymptotically_stable) << ok.verdict;
  EXPECT_EQ(ok.eigenvalues.size(), 15u);
  // The slowest pole is the x/y integrator's, near -Ki/Kp = -0.125 (a slow PID tail).
  double slowest = -1e9;
  for (const auto& l : ok.eigenvalues) slowest = std::max(slowest, l.real());
  EXPECT_NEAR(slowest, -1.5 / 12.0, 0.15 * 1.5 / 12.0);
  c.position.ki = {300, 300, 300};  // Routh: Ki < Kd Kp / m = 72 for the outer loop alone
  EXPECT_EQ(analyse_eigenvalues(cascaded_closed_loop(c, v)).stability, Stability::unstable);
}

TEST(CascadedClosedLoop, Lee2010GainsNeedTheRateFeedForward) {
  // Without the w_d feed-forward (not in this linearisation), the paper's position gains on its
  // own vehicle leave the horizontal loops slightly unstable: the analysis shows why lee2010.yaml
  // turns rate_feedforward on.
  VehicleParams v;
  v.mass = 4.34;
  v.J = Eigen::Vector3d(0.0820, 0.0845, 0.1377).asDiagonal();
  ControllerConfig c;
  c.position.kp = Eigen::Vector3d::Constant(16 * 4.34);
  c.position.kd = Eigen::Vector3d::Constant(5.6 * 4.34);
  c.position.ki = Eigen::Vector3d::Constant(1e-3);  // a trace of integral keeps the integrator modes off 0
  c.attitude_gains.k_R = Eigen::Vector3d::Constant(8.81);
  c.attitude_gains.k_w = Eigen::Vector3d::Constant(2.54);
  EXPECT_EQ(analyse_eigenvalues(cascaded_closed_loop(c, v)).stability, Stability::unstable);
}

TEST(ClosedLoopPoles, FollowTheControllerTypeTheDroneFlies) {
  // The panel's pole plot and any other caller get the same choice from controllers/analysis:
  // cascaded -> the 15-state cascaded loop; LQR -> A - B K of the motor-lag design (16 states);
  // open loop -> the plant's own 12 (all at 0 for a drag-free hover: nothing is closed).
  ControllerConfig c = seed_cascaded();
  const VehicleParams v = seed_vehicle();
  const auto cascaded = closed_loop_poles(c, v);
  EXPECT_EQ(cascaded, analyse_eigenvalues(cascaded_closed_loop(c, v)).eigenvalues);
  c.type = ControllerType::lqr;
  const LqrDesign d = design_hover_lqr(v, c.lqr);
  ASSERT_TRUE(d.care.ok);
  const auto lqr = closed_loop_poles(c, v);
  EXPECT_EQ(lqr.size(), static_cast<std::size_t>(d.A.rows()));
  for (const auto& l : lqr) EXPECT_LT(l.real(), 0.0);
  c.type = ControllerType::open_loop;
  const auto open = closed_loop_poles(c, v);
  EXPECT_EQ(open.size(), 12u);
  EXPECT_EQ(open, analyse_eigenvalues(d.plant.A).eigenvalues);
}
