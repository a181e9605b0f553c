// Accuracy of Bullet's first-order step, measured against references written apart from the
// simulator: a closed form for a hovering drone coasting against linear drag, an RK4
// integration of Euler's equations (tests/support.hpp) for a torque-free tumble with unequal
// inertia, and an RK4 reference flight of a closed-loop flip with the same controller. The error must shrink in proportion to the step (first order: halving the step
// halves it); the figures printed here are README's accuracy table.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/world.hpp"
#include "bare_world.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

std::shared_ptr<QuadrotorModel> seed_model() {
  return std::make_shared<QuadrotorModel>(load_model(test::source_path("assets/drones/seed_quad.yaml")));
}

/// One free quadrotor in a Bullet world with no ground; the rotors hold their speed.
using Free = test::BareWorld;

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
  ref = test::rk4_rotation(
      ref, m->inertia.asDiagonal(), [](const Eigen::Quaterniond&, const Eigen::Vector3d&) { return Eigen::Vector3d::Zero(); }, 1e-4,
      static_cast<int>(T / 1e-4));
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

namespace {

/// A reference flight written apart from the simulator: Newton-Euler rigid body (p, v, q, w) by
/// RK4 at 0.05 ms, the rotor model (thrust c_f w^2 along body z at each rotor, reaction torques
/// s_i c_d w^2, linear drag), the motors' exact first-order response to each held command, and
/// the same controller and mixer at their own rates (zero-order hold), no ground.
struct ReferenceFlight {
  const QuadrotorModel& m;
  std::unique_ptr<ctrl::Controller> controller;
  Mixer mixer;
  ctrl::State x;
  Eigen::Vector4d w;  // rotor speeds, rad/s
  double g;

  ReferenceFlight(const QuadrotorModel& model, const ctrl::State& x0, double gravity)
      : m(model),
        controller(ctrl::make_controller(model.controller, model.vehicle(gravity))),
        mixer(model.mixer()),
        x(x0),
        w(Eigen::Vector4d::Constant(model.hover_speed(gravity))),
        g(gravity) {}

  using Vec13 = Eigen::Matrix<double, 13, 1>;
  Vec13 deriv(const Vec13& s, const Eigen::Vector4d& speeds) const {
    const Eigen::Quaterniond q(s[6], s[7], s[8], s[9]);
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const Eigen::Vector3d v = s.segment<3>(3), w_B = s.tail<3>();
    Eigen::Vector3d f_B = Eigen::Vector3d::Zero(), tau_B = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const double u = speeds[i] * std::abs(speeds[i]);
      const Eigen::Vector3d thrust(0.0, 0.0, m.c_f * u);
      f_B += thrust;
      tau_B += Eigen::Vector3d(m.rotor_positions.col(i)).cross(thrust) + Eigen::Vector3d(0, 0, m.spins[i] * m.c_d * u);
    }
    f_B -= m.drag_linear.cwiseProduct(R.transpose() * v);
    const Eigen::Matrix3d J = m.inertia.asDiagonal();
    const Eigen::Quaterniond qd = q * Eigen::Quaterniond(0.0, w_B.x(), w_B.y(), w_B.z());
    Vec13 d;
    d.head<3>() = v;
    d.segment<3>(3) = R * f_B / m.mass - Eigen::Vector3d(0, 0, g);
    d.segment<4>(6) << 0.5 * qd.w(), 0.5 * qd.x(), 0.5 * qd.y(), 0.5 * qd.z();
    d.tail<3>() = J.inverse() * (tau_B - w_B.cross(J * w_B));
    return d;
  }

  void fly(const ctrl::Setpoint& sp, double seconds) {
    const double h = 5e-5, control_dt = 1.0 / m.controller.rate_hz;
    const int sub = static_cast<int>(std::lround(control_dt / h));
    Vec13 s;
    s << x.p_W, x.v_W, x.q_WB.w(), x.q_WB.x(), x.q_WB.y(), x.q_WB.z(), x.w_B;
    const long periods = std::lround(seconds / control_dt);
    for (long k = 0; k < periods; ++k) {
      x.p_W = s.head<3>();
      x.v_W = s.segment<3>(3);
      x.q_WB = Eigen::Quaterniond(s[6], s[7], s[8], s[9]).normalized();
      x.w_B = s.tail<3>();
      const Allocation a = mixer.allocate(controller->update(x, sp).as_vector());
      controller->report_saturation(a.saturated);
      const Eigen::Vector4d c = a.w_cmd.cwiseMax(m.w_min).cwiseMin(m.w_max), w0 = w;
      const auto speeds = [&](double t) { return Eigen::Vector4d(c + (w0 - c) * std::exp(-t / m.motor_tau)); };
      for (int j = 0; j < sub; ++j) {
        const double t = j * h;
        const Vec13 k1 = deriv(s, speeds(t));
        const Vec13 k2 = deriv(s + 0.5 * h * k1, speeds(t + 0.5 * h));
        const Vec13 k3 = deriv(s + 0.5 * h * k2, speeds(t + 0.5 * h));
        const Vec13 k4 = deriv(s + h * k3, speeds(t + h));
        s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        s.segment<4>(6).normalize();
      }
      w = speeds(control_dt);
    }
    x.p_W = s.head<3>();
    x.q_WB = Eigen::Quaterniond(s[6], s[7], s[8], s[9]).normalized();
  }
};

}  // namespace

TEST(Accuracy, ClosedLoopFlipAgainstAReferenceFlight) {
  // GIVEN a seed_quad flipped 120 degrees about x, 100 m up, hovering rotors, its own controller
  auto m = seed_model();
  m->ground_effect = false;
  m->rotor_inertia = 0.0;
  m->drag_rotor.setZero();
  ctrl::State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 100);
  x0.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(120.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  ctrl::Setpoint sp;
  sp.p_W = x0.p_W;
  const double T = 0.6;  // mid-manoeuvre: later the feedback hides the differences
  ReferenceFlight ref(*m, x0, 9.81);
  ref.fly(sp, T);
  // WHEN the simulator flies it at 500 Hz .. 4 kHz (controller at 500 Hz throughout)
  double err_p[4], err_q[4];
  std::printf("closed-loop 120-degree flip, 0.6 s (position error mm, attitude error deg):");
  for (int k = 0; k < 4; ++k) {
    test::TempDir dir("flipacc");
    Scene s;
    s.name = "flip";
    s.world.physics_hz = kRates[k];
    s.world.ground = false;
    DroneDesc d;
    d.name = "d";
    d.model = m;
    d.init.p_W = x0.p_W;
    d.init.q_WB = x0.q_WB;
    d.target = sp.p_W;
    d.controller = m->controller;
    s.drones.push_back(d);
    World w(s, 0);
    const long ticks = std::lround(T * kRates[k]);
    for (long t = 0; t < ticks; ++t) w.step();
    const ctrl::State got = w.drone(0).quad->state();
    err_p[k] = (got.p_W - ref.x.p_W).norm();
    err_q[k] = got.q_WB.angularDistance(ref.x.q_WB) * 180.0 / M_PI;
    std::printf(" %g Hz %.3g / %.3g", kRates[k], 1e3 * err_p[k], err_q[k]);
  }
  std::printf("\n");
  // THEN the simulator agrees with the reference, at first order in the step
  EXPECT_LT(err_p[1], 5e-3);  // README: 3.7 mm and 0.26 degrees at 1 kHz
  EXPECT_LT(err_q[1], 0.3);
  expect_first_order(err_p, "flip position");
  expect_first_order(err_q, "flip attitude");
}

TEST(Accuracy, GyroscopicRotorTorqueAgainstRk4) {
  // GIVEN a seed_quad (J_x = J_y) tumbling at 1 rad/s about a horizontal axis, its rotor pairs at
  // 400 and 600 rad/s (no reaction torque: c_d = 0, so only the rotors' gyroscopic torque
  // J_r (w x e_z) sum s_i w_i turns the body rate; the pairs balance, so thrust adds no torque)
  auto m = seed_model();
  m->ground_effect = false;
  m->drag_linear.setZero();
  m->drag_rotor.setZero();
  m->c_d = 0.0;
  m->motor_tau = 0.0;
  const Eigen::Vector4d speeds(400.0, 600.0, 400.0, 600.0);
  const double spin_sum = m->spins.dot(speeds);
  ASSERT_NE(spin_sum, 0.0);
  const Eigen::Vector3d w0(0.8, -0.6, 0.0);
  const double T = 5.0;
  // THEN Euler's equations with that torque, by RK4 at 0.1 ms, give the reference body rate
  const double J_r = m->rotor_inertia;
  test::RotationState ref;
  ref.w = w0;
  ref = test::rk4_rotation(
      ref, m->inertia.asDiagonal(),
      [&](const Eigen::Quaterniond&, const Eigen::Vector3d& w) {
        return Eigen::Vector3d(J_r * spin_sum * w.cross(Eigen::Vector3d::UnitZ()));
      },
      1e-4, static_cast<int>(T / 1e-4));
  // (the precession turns the rate by J_r |sum| / J_x = 2.4 rad/s: about two turns in 5 s)
  EXPECT_GT(std::abs(ref.w.x() - w0.x()) + std::abs(ref.w.y() - w0.y()), 0.1);
  double err[4];
  std::printf("gyroscopic precession 5 s (body-rate error rad/s):");
  for (int k = 0; k < 4; ++k) {
    InitialState init;
    init.p_W = Eigen::Vector3d(0, 0, 100);
    init.w_B = w0;
    Free f(*m, init, 0.0, 1.0 / kRates[k]);
    f.quad.set_rotor_speeds(speeds);
    f.run(T);
    err[k] = (f.quad.state().w_B - ref.w).norm();
    std::printf(" %g Hz %.3g", kRates[k], err[k]);
  }
  std::printf("\n");
  EXPECT_LT(err[1], 1e-4);  // README: below 1e-4 rad/s after 5 s at 1 kHz
  // AND the error shrinks with the step at least as fast as the first-order cases' (here faster:
  // the term is evaluated at mid-step)
  for (int k = 0; k + 1 < 4; ++k) EXPECT_GT(err[k] / err[k + 1], 1.7) << kRates[k] << " -> " << kRates[k + 1] << " Hz";
}
