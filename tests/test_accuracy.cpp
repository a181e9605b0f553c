// Accuracy of Bullet's first-order step, measured against references written apart from the
// simulator: a closed form for a hovering drone coasting against linear drag, and an RK4
// integration of Euler's equations (tests/support.hpp) for a torque-free tumble with unequal
// inertia. The error must shrink in proportion to the step (first order: halving the step
// halves it); the figures printed here are README's accuracy table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/world.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

std::shared_ptr<QuadrotorModel> seed_model() {
  return std::make_shared<QuadrotorModel>(load_model(test::source_path("assets/drones/seed_quad.yaml")));
}

/// One free quadrotor in a Bullet world with no ground; the rotors hold their speed.
struct Free {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  Airframe frame;
  Quadrotor quad;
  double dt;
  Free(const QuadrotorModel& m, const InitialState& init, double g, double dt_) : frame(m), quad(m, frame, init, dt_), dt(dt_) {
    world.setGravity(btVector3(0, 0, -g));
    world.addRigidBody(&quad.body());
  }
  ~Free() { world.removeRigidBody(&quad.body()); }
  void run(double seconds) {
    const long n = std::lround(seconds / dt);
    for (long k = 0; k < n; ++k) {
      quad.update_motors();
      quad.apply_forces(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
      world.stepSimulation(dt, 0);
      quad.settle_attitude_sign();
    }
  }
};

const double kRates[] = {500.0, 1000.0, 2000.0, 4000.0};

void expect_first_order(const double (&err)[4], const char* what) {
  for (int k = 0; k + 1 < 4; ++k) {
    const double ratio = err[k] / err[k + 1];
    EXPECT_GT(ratio, 1.7) << what << " " << kRates[k] << " -> " << kRates[k + 1] << " Hz";
    EXPECT_LT(ratio, 2.3) << what << " " << kRates[k] << " -> " << kRates[k + 1] << " Hz";
  }
}

}  // namespace

TEST(Accuracy, HoverCoastingAgainstDragConvergesAtFirstOrder) {
  // GIVEN a seed_quad at hover speed, level, 100 m up, moving at (2, 1, 0) m/s, linear drag only
  auto m = seed_model();
  m->ground_effect = false;
  m->rotor_inertia = 0.0;
  const Eigen::Vector3d v0(2.0, 1.0, 0.0);
  const double b = m->drag_linear.x(), T = 5.0;
  // THEN v(t) = v0 e^{-bt/m}, p(t) = p0 + v0 (m/b)(1 - e^{-bt/m}): the closed form
  const Eigen::Vector3d p_exact = Eigen::Vector3d(0, 0, 100) + v0 * (m->mass / b) * (1.0 - std::exp(-b * T / m->mass));
  double err[4];
  std::printf("hover coasting 5 s (p error, mm):");
  for (int k = 0; k < 4; ++k) {
    InitialState init;
    init.p_W = Eigen::Vector3d(0, 0, 100);
    init.v_W = v0;
    init.rotor_speed = m->hover_speed(9.81);
    Free f(*m, init, 9.81, 1.0 / kRates[k]);
    f.run(T);
    err[k] = (f.quad.state().p_W - p_exact).norm();
    std::printf(" %g Hz %.4g", kRates[k], 1e3 * err[k]);
  }
  std::printf("\n");
  EXPECT_LT(err[1], 5e-3);  // README: under 5 mm after 5 s at 1 kHz
  expect_first_order(err, "coasting");
}

TEST(Accuracy, TorqueFreeTumbleConvergesAtFirstOrder) {
  // GIVEN an airframe with unequal inertia (0.01, 0.014, 0.02) tumbling at 3.7 rad/s, rotors off
  auto m = seed_model();
  m->inertia = Eigen::Vector3d(0.01, 0.014, 0.02);
  m->drag_linear.setZero();
  m->rotor_inertia = 0.0;
  const Eigen::Vector3d w0 = Eigen::Vector3d(3.0, 0.3, 2.1);
  const double T = 10.0;
  // THEN Euler's equations by RK4 at 0.1 ms give the reference attitude
  test::RotationState ref;
  ref.w = w0;
  ref = test::rk4_rotation(ref, m->inertia.asDiagonal(), [](const Eigen::Quaterniond&, const Eigen::Vector3d&) {
    return Eigen::Vector3d::Zero();
  }, 1e-4, static_cast<int>(T / 1e-4));
  double err[4], energy_loss[4];
  std::printf("torque-free tumble 10 s (attitude error deg, kinetic energy lost %%):");
  for (int k = 0; k < 4; ++k) {
    InitialState init;
    init.p_W = Eigen::Vector3d(0, 0, 100);
    init.w_B = w0;
    init.rotor_speed = 0.0;
    Free f(*m, init, 0.0, 1.0 / kRates[k]);
    f.run(T);
    const ctrl::State s = f.quad.state();
    err[k] = s.q_WB.angularDistance(ref.q) * 180.0 / M_PI;
    const auto energy = [&](const Eigen::Vector3d& w) { return 0.5 * w.dot(m->inertia.asDiagonal() * w); };
    energy_loss[k] = 100.0 * (1.0 - energy(s.w_B) / energy(w0));
    std::printf(" %g Hz %.3g / %.3g", kRates[k], err[k], energy_loss[k]);
  }
  std::printf("\n");
  EXPECT_LT(err[1], 5.0);  // README: a few degrees after 10 s at 1 kHz
  expect_first_order(err, "tumble attitude");
  expect_first_order(energy_loss, "tumble energy");
}
