// Physics: free fall, hover, rotor imbalance against an independent Newton-Euler RK4,
// forces applied once per step, crash handling, determinism; the trimmed Bullet world against Bullet's own.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>
#include <vector>

#include "engine/runner.hpp"
#include "engine/world.hpp"
#include "bare_world.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

std::shared_ptr<QuadrotorModel> seed_model() {
  return std::make_shared<QuadrotorModel>(load_model(test::source_path("assets/drones/seed_quad.yaml")));
}

DroneDesc drone(const std::string& name, std::shared_ptr<const QuadrotorModel> model, const Eigen::Vector3d& p, ctrl::ControllerType type) {
  DroneDesc d;
  d.name = name;
  d.model = std::move(model);
  d.init.p_W = p;
  d.target = p;
  d.controller = d.model->controller;
  d.controller.type = type;
  return d;
}

using test::BareWorld;

}  // namespace

TEST(Physics, FreeFallMatchesHalfGTSquared) {
  // GIVEN a drone with its rotors stopped, no drag, 100 m up
  auto m = seed_model();
  m->drag_linear.setZero();
  InitialState init;
  init.p_W = {0, 0, 100};
  init.rotor_speed = 0.0;
  BareWorld w(*m, init, 9.81, 1e-3);
  // WHEN it falls for 1 s
  for (int i = 0; i < 1000; ++i) w.step();
  // THEN it dropped 1/2 g t^2 within the semi-implicit Euler error g t dt / 2 ...
  const double drop = 100.0 - w.quad.state().p_W.z();
  const double t = 1.0, dt = 1e-3, g = 9.81;
  EXPECT_NEAR(drop, 0.5 * g * t * t, 0.5 * g * t * dt + 1e-9);
  // ... and exactly the symplectic-Euler sum g dt^2 n (n + 1) / 2.
  EXPECT_NEAR(drop, g * dt * dt * 1000 * 1001 / 2.0, 1e-9);
  EXPECT_NEAR(w.quad.state().v_W.z(), -g * t, 1e-9);
}

TEST(Physics, HoverFeedForwardHoldsAltitude) {
  Scene s;
  s.drones.push_back(drone("h", seed_model(), {0, 0, 2}, ctrl::ControllerType::open_loop));
  World w(s, 0);
  for (int i = 0; i < 5000; ++i) w.step();
  const ctrl::State st = w.drone(0).quad->state();
  EXPECT_NEAR(st.p_W.z(), 2.0, 1e-6);
  EXPECT_NEAR(st.p_W.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(st.v_W.norm(), 0.0, 1e-6);
}

TEST(Physics, ForcesAreAppliedOncePerStepAndCleared) {
  // GIVEN a hovering open-loop drone and a 2 N upward push for 0.5 s
  Scene s;
  s.drones.push_back(drone("p", seed_model(), {0, 0, 2}, ctrl::ControllerType::open_loop));
  EventDesc e;
  e.t = 0.0;
  e.tick = 0;
  e.kind = EventDesc::Kind::push;
  e.force = {0, 0, 2.0};
  e.duration = 0.5;
  s.events.push_back(e);
  World w(s, 0);
  // WHEN stepped through the push
  for (int i = 0; i < 500; ++i) {
    w.step();
    // THEN Bullet holds no leftover force after any step
    ASSERT_EQ(to_eigen(w.drone(0).quad->body().getTotalForce()).norm(), 0.0);
    ASSERT_EQ(to_eigen(w.drone(0).quad->body().getTotalTorque()).norm(), 0.0);
  }
  // AND the velocity is F/m t less the drag it met: with forces piling up it would be far larger.
  const double vz = w.drone(0).quad->state().v_W.z();
  const double b = 0.1;                                          // seed_quad vertical drag, N/(m/s)
  const double expected = 2.0 / b * (1.0 - std::exp(-b * 0.5));  // dv/dt = 2 - b v, m = 1
  EXPECT_NEAR(vz, expected, 2e-3);
}

TEST(Physics, RotorImbalanceRotatesAsNewtonEulerPredicts) {
  // GIVEN rotor speeds off hover on every rotor (roll, pitch and yaw torque together), motors
  // already at speed, no gravity so only rotation matters
  auto m = seed_model();
  m->motor_tau = 0.0;
  m->drag_linear.setZero();
  const double wh = m->hover_speed();
  const Eigen::Vector4d w_rot(wh + 3.0, wh - 2.0, wh + 1.0, wh + 4.0);
  InitialState init;
  init.p_W = {0, 0, 10};
  init.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized()));
  init.w_B = {0.3, -0.2, 0.5};
  BareWorld w(*m, init, 0.0, 1e-3);
  w.quad.set_rotor_speeds(w_rot);

  // The torque written out by hand from the geometry: sum r_i x (0, 0, c_f u_i) + s_i c_d u_i e3.
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const double u = w_rot[i] * w_rot[i];
    tau += Eigen::Vector3d(m->rotor_positions.col(i)).cross(Eigen::Vector3d(0, 0, m->c_f * u));
    tau.z() += m->spins[i] * m->c_d * u;
  }
  // WHEN both integrate 0.5 s
  for (int i = 0; i < 500; ++i) w.step();
  test::RotationState ref;
  ref.q = init.q_WB;
  ref.w = init.w_B;
  ref = test::rk4_rotation(
      ref, m->inertia.asDiagonal(), [&](const Eigen::Quaterniond&, const Eigen::Vector3d&) { return tau; }, 1e-4, 5000);
  // THEN body rates and attitude agree to the first-order integrator's accuracy
  const ctrl::State st = w.quad.state();
  EXPECT_GT(ref.w.norm(), 1.0);  // it really spun up
  EXPECT_LT((st.w_B - ref.w).norm(), 0.01 * ref.w.norm());
  EXPECT_LT(st.q_WB.angularDistance(ref.q), 0.01);
}

TEST(Physics, CrashedDroneIsFlaggedAndTheOthersFlyOn) {
  Scene s;
  auto m = seed_model();
  s.drones.push_back(drone("ok", m, {0, 0, 2}, ctrl::ControllerType::cascaded));
  s.drones.push_back(drone("flipped", m, {3, 0, 3}, ctrl::ControllerType::open_loop));
  s.drones.back().init.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  s.drones.push_back(drone("nan", m, {-3, 0, 2}, ctrl::ControllerType::cascaded));
  World w(s, 0);
  for (int i = 0; i < 100; ++i) w.step();
  // A non-finite state appears on one drone.
  w.drone(2).quad->body().setLinearVelocity(btVector3(std::numeric_limits<double>::quiet_NaN(), 0, 0));
  for (int i = 0; i < 2900; ++i) w.step();
  EXPECT_TRUE(w.drone(1).crashed);  // thrust pointing down: it hits the ground hard
  EXPECT_NE(w.drone(1).crash_reason.find("ground"), std::string::npos);
  EXPECT_TRUE(w.drone(2).crashed);
  EXPECT_NE(w.drone(2).crash_reason.find("non-finite"), std::string::npos);
  EXPECT_FALSE(w.drone(2).in_world);
  EXPECT_FALSE(w.drone(0).crashed);
  EXPECT_NEAR((w.drone(0).quad->state().p_W - Eigen::Vector3d(0, 0, 2)).norm(), 0.0, 1e-3);
}

TEST(Physics, TwoRunsGiveByteIdenticalTelemetry) {
  test::TempDir a("det_a"), b("det_b"), c("det_c");
  Scene s = load_scene(test::source_path("scenes/default.yaml"));
  s.world.wind.turbulence = 0.5;  // exercise the seeded gusts too
  RunOptions o;
  o.duration = 3.0;
  o.out_dir = a.str();
  run_scene(s, o);
  o.out_dir = b.str();
  run_scene(s, o);
  o.out_dir = c.str();
  o.seed = 99;
  run_scene(s, o);
  const std::string ta = test::read_file(a.str() + "/telemetry.csv");
  EXPECT_GT(ta.size(), 10000u);
  EXPECT_EQ(ta, test::read_file(b.str() + "/telemetry.csv"));
  EXPECT_NE(ta, test::read_file(c.str() + "/telemetry.csv"));  // another seed, other gusts
}

TEST(Physics, ThreadedStepsAreBitIdenticalToSerialOnes) {
  // GIVEN a swarm large enough to be split over threads, with pushes and target changes
  Scene s;
  auto m = seed_model();
  for (int i = 0; i < 600; ++i) {
    s.drones.push_back(drone("d" + std::to_string(i), m, {2.0 * (i % 25), 2.0 * (i / 25), 2.0}, ctrl::ControllerType::cascaded));
    s.drones.back().target += Eigen::Vector3d(0.3, -0.2, 0.1);
  }
  const auto fly = [&](const char* threads) {
    setenv("DRONESIM_THREADS", threads, 1);
    World w(s, 0);
    unsetenv("DRONESIM_THREADS");
    for (int k = 0; k < 300; ++k) w.step();
    std::vector<double> out;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const ctrl::State st = w.drone(i).quad->state();
      out.insert(out.end(), {st.p_W.x(), st.p_W.y(), st.p_W.z(), st.q_WB.w(), st.q_WB.x(), st.w_B.z()});
    }
    return std::make_pair(w.threads(), out);
  };
  // WHEN flown with one thread and with two
  const auto [t1, serial] = fly("1");
  const auto [t2, threaded] = fly("2");
  // THEN the states agree to the last bit
  EXPECT_EQ(t1, 1u);
  EXPECT_EQ(t2, 2u);
  EXPECT_EQ(serial, threaded);
}

TEST(ParallelFor, RunsEveryIndexExactlyOnceWhateverTheThreadsAndTheSize) {
  for (const unsigned threads : {1u, 2u, 3u}) {
    ParallelFor pool(threads);
    for (const std::size_t n : {0ul, 1ul, 3ul, 5ul, 6ul, 17ul, 1000ul, 1001ul}) {
      // GIVEN a count per index
      std::vector<std::atomic<int>> seen(n);
      // WHEN the pool runs over them (twice: the second run must start from the first block again)
      for (int run = 0; run < 2; ++run) {
        pool.run(n, [&](std::size_t begin, std::size_t end) {
          EXPECT_LE(begin, end);
          for (std::size_t i = begin; i < end; ++i) seen[i].fetch_add(1);
        });
      }
      // THEN each index ran once a run
      for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i].load(), 2) << threads << " threads, n " << n << ", index " << i;
    }
  }
}

TEST(ParallelFor, AThreadHeldUpLeavesTheRestOfItsShareToTheOthers) {
  // GIVEN two threads, and a body that holds the worker up in the first block it takes
  ParallelFor pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> held{false};
  std::atomic<std::size_t> by_caller{0}, by_worker{0};
  const std::size_t n = 1600;
  // WHEN the pool runs over n indices
  pool.run(n, [&](std::size_t begin, std::size_t end) {
    if (std::this_thread::get_id() == caller) {
      by_caller += end - begin;
      return;
    }
    if (!held.exchange(true)) std::this_thread::sleep_for(std::chrono::milliseconds(200));
    by_worker += end - begin;
  });
  // THEN the caller took every block but the one the worker was held up in (a static split
  // would have left the worker half)
  EXPECT_EQ(by_caller + by_worker, n);
  EXPECT_LE(by_worker.load(), n / 16);
}

TEST(Physics, LargeSwarmsStepOnTwoThreadsByDefault) {
  // GIVEN no DRONESIM_THREADS, a swarm of 600 and one of 100
  unsetenv("DRONESIM_THREADS");
  const auto swarm = [](int n) {
    Scene s;
    for (int i = 0; i < n; ++i) s.drones.push_back(drone("d" + std::to_string(i), seed_model(), {2.0 * i, 0.0, 2.0}, ctrl::ControllerType::cascaded));
    return s;
  };
  const Scene large = swarm(600), small = swarm(100);
  // WHEN each is built
  const World a(large, 0), b(small, 0);
  // THEN the large one steps on two threads (at most the cores this process may use), the small one on one
  EXPECT_EQ(a.threads(), std::min(2u, available_cores()));
  EXPECT_EQ(b.threads(), 1u);
  EXPECT_GE(available_cores(), 1u);
}

TEST(Physics, DronesThatTouchCountACollisionEachAndFlyOn) {
  // Two hovering drones 10 cm apart (edge to edge), one pushed into the other once.
  Scene s;
  auto m = seed_model();
  s.drones.push_back(drone("left", m, {0, -0.35, 2}, ctrl::ControllerType::cascaded));
  s.drones.push_back(drone("right", m, {0, 0.35, 2}, ctrl::ControllerType::cascaded));
  EventDesc push;
  push.kind = EventDesc::Kind::push;
  push.tick = 100;
  push.force = {0, 12, 0};
  push.duration = 0.3;
  push.drone = 0;
  s.events.push_back(push);
  World w(s, 0);
  for (int k = 0; k < 3000; ++k) w.step();
  EXPECT_GE(w.drone(0).collisions, 1);
  EXPECT_EQ(w.drone(0).collisions, w.drone(1).collisions);
  EXPECT_LT(w.drone(0).collisions, 5);  // one bump, not one per step in contact
}

// --- Motor lag alignment, rotor inertia, ground effect, quaternion continuity (issue 10) ---

TEST(Motors, ForcesUseTheStepMeanOfTheExactFirstOrderResponse) {
  // GIVEN a motor at 300 rad/s commanded to 700 (tau = 20 ms, 1 ms steps)
  auto m = seed_model();
  InitialState init;
  init.p_W = Eigen::Vector3d(0, 0, 50);
  init.rotor_speed = 300.0;
  BareWorld w(*m, init, 9.81, 1e-3);
  w.quad.set_rotor_commands(Eigen::Vector4d::Constant(700.0));
  // WHEN it runs 30 steps THEN each step's speed for the forces is the mean of
  // w(t) = 700 - 400 exp(-t / tau) over that step: (1/dt) times its integral from a to b.
  const double tau = m->motor_tau, dt = 1e-3;
  const auto exact = [&](double t) { return 700.0 - 400.0 * std::exp(-t / tau); };  // at step ends
  double integral = 0.0;
  for (int k = 0; k < 30; ++k) {
    w.step();
    const double a = k * dt, b = (k + 1) * dt;
    const double mean = 700.0 - 400.0 * tau / dt * (std::exp(-a / tau) - std::exp(-b / tau));
    ASSERT_NEAR(w.quad.mean_rotor_speeds()[0], mean, 1e-9) << k;
    ASSERT_NEAR(w.quad.rotor_speeds()[0], exact(b), 1e-9) << k;
    integral += w.quad.mean_rotor_speeds()[0] * dt;
  }
  // The angle turned is the exact integral of the speed (no one-step lead).
  const double exact_integral = 700.0 * 0.03 - 400.0 * tau * (1.0 - std::exp(-0.03 / tau));
  EXPECT_NEAR(integral, exact_integral, 1e-9);
  EXPECT_NEAR(std::abs(w.quad.rotor_angles()[0]), exact_integral, 1e-9);
}

TEST(RotorInertia, SpinUpReactionMatchesTheClosedForm) {
  // GIVEN a drone with J_r = 6e-5 kg m^2 whose two s = +1 rotors speed up (the others hold)
  auto m = seed_model();
  m->rotor_inertia = 6e-5;
  InitialState init;
  init.p_W = Eigen::Vector3d(0, 0, 50);
  init.rotor_speed = 400.0;
  BareWorld w(*m, init, 0.0, 1e-3);
  Eigen::Vector4d cmd = Eigen::Vector4d::Constant(400.0);
  for (int i = 0; i < 4; ++i) {
    if (m->spins[i] > 0) cmd[i] = 600.0;
  }
  w.quad.set_rotor_commands(cmd);
  // WHEN the motors take one step and the forces go on
  w.quad.update_motors();
  w.quad.apply_forces(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // THEN torque z = sum s_i c_d w_bar_i^2 + J_r sum s_i w_dot_i, w_dot = (w_end - w_start) / dt
  const double w_end = 600.0 - 200.0 * std::exp(-1e-3 / m->motor_tau);
  const double w_bar = 600.0 - 200.0 * m->motor_tau / 1e-3 * (1.0 - std::exp(-1e-3 / m->motor_tau));
  const double drag = 2.0 * m->c_d * (w_bar * w_bar - 400.0 * 400.0);
  const double spin_up = 6e-5 * 2.0 * (w_end - 400.0) / 1e-3;
  EXPECT_GT(spin_up, 0.5 * std::abs(drag));  // the reaction term matters here
  EXPECT_NEAR(w.quad.body().getTotalTorque().z(), drag + spin_up, 1e-9);
}

TEST(RotorInertia, GyroscopicTorqueMatchesTheClosedForm) {
  // GIVEN a level drone rolling at 2 rad/s with unequal rotor speeds (sum s_i w_i = 2 * 100)
  auto m = seed_model();
  m->rotor_inertia = 6e-5;
  m->drag_linear.setZero();
  InitialState init;
  init.p_W = Eigen::Vector3d(0, 0, 50);
  init.w_B = Eigen::Vector3d(2.0, 0.0, 0.0);
  BareWorld w(*m, init, 0.0, 1e-3);
  Eigen::Vector4d speeds;
  for (int i = 0; i < 4; ++i) speeds[i] = m->spins[i] > 0 ? 550.0 : 450.0;
  w.quad.set_rotor_speeds(speeds);
  w.quad.apply_forces(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  // THEN the torque has J_r (w_B x e_z) sum s_i w_i = 6e-5 * (0, -2, 0) * 200 on top of the
  // rotor moments (whose x and y parts cancel for this symmetric layout).
  const btVector3 tau = w.quad.body().getTotalTorque();
  EXPECT_NEAR(tau.x(), 0.0, 1e-9);
  EXPECT_NEAR(tau.y(), -6e-5 * 2.0 * 200.0, 1e-9);
  const double yaw = 2.0 * m->c_d * (550.0 * 550.0 - 450.0 * 450.0);
  EXPECT_NEAR(tau.z(), yaw, 1e-9);
}

TEST(GroundEffect, ThrustGainFollowsCheesemanBennettAndIsClamped) {
  // GIVEN level drones at several heights with their rotors at a fixed speed, no drag
  auto m = seed_model();
  m->drag_linear.setZero();
  const double R = m->prop_radius, f0 = 4.0 * m->c_f * 400.0 * 400.0;
  for (double h : {0.02, 0.05, 0.1, 0.2, 0.5, 2.0}) {
    InitialState init;
    init.p_W = Eigen::Vector3d(0, 0, h);
    init.rotor_speed = 400.0;
    BareWorld w(*m, init, 0.0, 1e-3);
    w.quad.set_ground_effect(true);
    w.quad.apply_forces(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    // THEN T / T_inf = 1 / (1 - (R / 4h)^2), with h held at R/2 and above (gain <= 4/3)
    const double hh = std::max(h, R / 2);
    const double expected = 1.0 / (1.0 - std::pow(R / (4.0 * hh), 2));
    EXPECT_NEAR(w.quad.body().getTotalForce().z() / f0, expected, 1e-12) << h;
    EXPECT_LE(expected, 4.0 / 3.0 + 1e-12);
  }
  EXPECT_NEAR(Quadrotor::ground_effect_gain(R, 0.0), 4.0 / 3.0, 1e-12);
}

TEST(GroundEffect, ALowHoverNeedsLessRotorSpeed) {
  // GIVEN two drones hovering 12 cm up (7 cm of clearance), one with ground effect, one without
  test::TempDir dir("ground_effect");
  const Scene s = load_scene(dir.write("g.yaml", R"(
name: ge
duration: 6
drones:
  - {name: on, model: seed_quad, position: [0, 0, 0.12]}
  - {name: off, model: seed_quad, position: [3, 0, 0.12], ground_effect: false}
)"));
  World w(s, 0);
  for (int k = 0; k < 12000; ++k) w.step();  // 12 s: the integrator takes up the 4.5 % extra thrust
  // THEN both hold the height, the first on slower rotors: gain 1/(1 - (0.1/0.48)^2) = 1.0454
  // means a speed ratio of 1/sqrt(1.0454) = 0.978
  const double gain = Quadrotor::ground_effect_gain(0.1, 0.12);
  EXPECT_NEAR(gain, 1.0 / (1.0 - std::pow(0.1 / 0.48, 2)), 1e-12);
  const double on = w.drone(0).quad->rotor_speeds().mean(), off = w.drone(1).quad->rotor_speeds().mean();
  EXPECT_NEAR(on / off, 1.0 / std::sqrt(gain), 0.002);
  for (int i : {0, 1}) EXPECT_NEAR(w.drone(i).quad->state().p_W.z(), 0.12, 0.005);
}

TEST(Telemetry, QuaternionStaysOnOneHemisphereWhileTumbling) {
  // GIVEN a drone tumbling freely (rotors off, 40 m up) about an unequal-inertia axis
  test::TempDir dir("tumble");
  const Scene s = load_scene(dir.write("t.yaml", R"(
name: tumble
duration: 2
world: {gravity: 0, ground: false}
drones:
  - {name: d, model: seed_quad, position: [0, 0, 40], angular_velocity: [3.0, 0.2, 2.0], rotor_speed: 0,
     controller: {type: open_loop}}
)"));
  World w(s, 0);
  Eigen::Quaterniond prev = w.drone(0).quad->state().q_WB;
  double largest = 0.0;
  for (int k = 0; k < 10000; ++k) {
    w.step();
    const Eigen::Quaterniond q = w.drone(0).quad->state().q_WB;
    largest = std::max(largest, (q.coeffs() - prev.coeffs()).norm());
    prev = q;
  }
  // THEN consecutive quaternions (1 ms apart) are close: no jumps of |dq| = 2
  EXPECT_LT(largest, 0.01);
}

TEST(Telemetry, TheAttitudeReadBetweenSlowControlStepsIsTheOneASignSettledEveryTickGives) {
  // GIVEN a drone spinning at 150 rad/s (a half turn in 21 ms) whose controller runs at 10 Hz, so
  // that the world settles the quaternion's sign only every few ticks between control steps
  test::TempDir dir("spin");
  const Scene s = load_scene(dir.write("s.yaml", R"(
name: spin
duration: 1
world: {gravity: 0, ground: false}
drones:
  - {name: d, model: seed_quad, position: [0, 0, 40], angular_velocity: [20.0, 5.0, 150.0], rotor_speed: 0,
     controller: {type: open_loop, rate_hz: 10, position_rate_hz: 10}}
)"));
  World w(s, 0);
  // WHEN the world steps, and the body's attitude is followed here with its sign settled every tick
  Eigen::Quaterniond ref = w.drone(0).quad->state().q_WB;
  for (int k = 0; k < 1000; ++k) {
    w.step();
    Eigen::Quaterniond q = to_eigen(w.drone(0).quad->body().getWorldTransform().getRotation());
    if (q.dot(ref) < 0.0) q.coeffs() = -q.coeffs();
    ref = q;
    // THEN state() reads exactly that quaternion on every tick
    ASSERT_EQ(w.drone(0).quad->state().q_WB.coeffs(), q.coeffs()) << "tick " << k + 1;
  }
}

TEST(Faults, ALostPropellerLeavesThreeRotorsOfThrustAndAStuckMotorIgnoresItsCommand) {
  // GIVEN a level drone, no drag, rotors at w with rotor 2 (index 1) lost
  auto m = seed_model();
  m->drag_linear.setZero();
  m->drag_rotor.setZero();
  m->rotor_inertia = 0.0;
  InitialState init;
  init.p_W = {0, 0, 50};
  init.rotor_speed = 600.0;
  BareWorld b(*m, init, 9.81, 1e-3);
  b.quad.set_rotor_commands(Eigen::Vector4d::Constant(600.0));
  b.quad.set_rotor_fault(1, 0.0);
  // WHEN it flies 0.05 s (too short to tilt much)
  b.run(0.05);
  // THEN it accelerates with three rotors' thrust: a_z = 3 c_f w^2 / m - g
  const double a_z = 3.0 * m->c_f * 600.0 * 600.0 / m->mass - 9.81;
  EXPECT_NEAR(b.quad.state().v_W.z(), a_z * 0.05, 0.02 * std::abs(a_z * 0.05) + 1e-3);
  // and rolls about +x: the rotor at +y, opposite the dead one at -y, is no longer balanced.
  EXPECT_GT(b.quad.state().w_B.x(), 0.1);

  // A stuck motor: commanded to 0, rotor 3 stays at 500 rad/s (through its own lag).
  BareWorld c(*m, init, 9.81, 1e-3);
  c.quad.set_rotor_fault(2, 1.0, 500.0);
  c.quad.set_rotor_commands(Eigen::Vector4d::Zero());
  c.run(0.5);  // 25 motor time constants
  EXPECT_NEAR(c.quad.rotor_speeds()[2], 500.0, 1e-6);
  EXPECT_NEAR(c.quad.rotor_speeds()[0], 0.0, 1e-6);
}

namespace {

/// A bare Bullet world of type W (Bullet's own or the simulator's) with solver S, gravity along
/// -z, and the bodies added to it (removed again before the world goes).
template <class W, class S = btSequentialImpulseConstraintSolver>
struct BareBullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  S solver;
  W world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btRigidBody>> bodies;

  BareBullet() { world.setGravity(btVector3(0, 0, -9.81)); }
  ~BareBullet() {
    for (const auto& b : bodies) world.removeRigidBody(b.get());
  }
  /// A body of `mass` (0: static) at p, never deactivated.
  btRigidBody& add(btCollisionShape* shape, double mass, const btVector3& p) {
    btVector3 inertia(0, 0, 0);
    if (mass > 0) shape->calculateLocalInertia(mass, inertia);
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform.setOrigin(p);
    bodies.push_back(std::make_unique<btRigidBody>(info));
    bodies.back()->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(bodies.back().get());
    return *bodies.back();
  }
};

/// A small Bullet scene stepped by world type W: a tumbling box dropped onto a slab, a second box
/// thrown into it, a damped box, and a fast sphere fired at a thin wall (with a CCD threshold
/// when `ccd`). Returns, per step, 18 numbers per dynamic body (per row: the basis row, the
/// origin's, the linear and the angular velocity's coordinate), the sphere's last.
template <class W>
std::vector<double> bullet_scene_trace(bool ccd, int steps) {
  btBoxShape slab(btVector3(50, 50, 1)), box(btVector3(0.1, 0.1, 0.03)), wall(btVector3(0.01, 2, 2));
  btSphereShape ball(0.01);
  BareBullet<W> bare;
  bare.add(&slab, 0, btVector3(0, 0, -1));
  btRigidBody& tumbler = bare.add(&box, 0.03, btVector3(0, 0, 0.5));
  tumbler.setAngularVelocity(btVector3(8, -5, 20));
  btRigidBody& thrown = bare.add(&box, 0.03, btVector3(-1, 0, 0.3));
  thrown.setLinearVelocity(btVector3(4, 0, 1));
  thrown.setAngularVelocity(btVector3(0, 30, 0));
  btRigidBody& damped = bare.add(&box, 0.03, btVector3(2, 2, 1));
  damped.setDamping(0.3, 0.5);
  damped.setAngularVelocity(btVector3(3, 3, 3));
  bare.add(&wall, 0, btVector3(5, 0, 1));
  btRigidBody& bullet = bare.add(&ball, 0.001, btVector3(4, 0, 1));
  bullet.setLinearVelocity(btVector3(200, 0, 0));  // 20 cm a step at 1 kHz: through a 2 cm wall without CCD
  if (ccd) {
    bullet.setCcdMotionThreshold(0.005);
    bullet.setCcdSweptSphereRadius(0.01);
  }
  std::vector<double> trace;
  for (int k = 0; k < steps; ++k) {
    // Forces and torques of their own on two bodies (the solver turns them into impulses).
    tumbler.applyCentralForce(btVector3(0.01, -0.02, 0.2));
    tumbler.applyTorque(btVector3(1e-4, -2e-4, 5e-5));
    thrown.applyTorque(btVector3(-3e-4, 0.0, 1e-4));
    bare.world.stepSimulation(1e-3, 0);
    for (const auto& b : bare.bodies) {
      if (b->isStaticObject()) continue;
      const btTransform& T = b->getWorldTransform();
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) trace.push_back(T.getBasis()[r][c]);
        trace.push_back(T.getOrigin()[r]);
        trace.push_back(b->getLinearVelocity()[r]);
        trace.push_back(b->getAngularVelocity()[r]);
      }
    }
  }
  return trace;
}

}  // namespace

TEST(FlightWorld, StepsEveryBodyBitForBitAsBulletsOwnWorld) {
  // GIVEN bodies that tumble, collide, land, are damped and (one) use CCD against a thin wall
  // WHEN the same scene is stepped 1500 times in Bullet's world and in the simulator's
  const std::vector<double> bullet = bullet_scene_trace<btDiscreteDynamicsWorld>(true, 1500);
  const std::vector<double> ours = bullet_scene_trace<FlightDynamicsWorld>(true, 1500);
  // THEN every transform and velocity is the same to the bit, step by step
  ASSERT_EQ(bullet.size(), ours.size());
  for (std::size_t k = 0; k < bullet.size(); ++k) {
    // The bits, not ==: a -0 where Bullet has +0 would show in telemetry.
    ASSERT_EQ(std::bit_cast<std::uint64_t>(bullet[k]), std::bit_cast<std::uint64_t>(ours[k])) << "value " << k % 72 << " of step " << k / 72;
  }
  EXPECT_EQ(bullet_scene_trace<btDiscreteDynamicsWorld>(false, 300), bullet_scene_trace<FlightDynamicsWorld>(false, 300));
}

namespace {

/// Bullet's solver, counting the bodies it is handed.
struct CountingSolver : btSequentialImpulseConstraintSolver {
  long bodies = 0;
  btScalar solveGroup(btCollisionObject** b, int nb, btPersistentManifold** m, int nm, btTypedConstraint** c, int nc,
                      const btContactSolverInfo& info, btIDebugDraw* draw, btDispatcher* dispatcher) override {
    bodies += nb;
    return btSequentialImpulseConstraintSolver::solveGroup(b, nb, m, nm, c, nc, info, draw, dispatcher);
  }
};

/// Bodies handed to the solver over 10 steps: ten boxes in the air far apart, one on a slab.
template <class W>
long bodies_solved() {
  btBoxShape slab(btVector3(50, 50, 1)), box(btVector3(0.1, 0.1, 0.03));
  BareBullet<W, CountingSolver> bare;
  bare.add(&slab, 0, btVector3(0, 0, -1));
  for (int i = 0; i < 10; ++i) bare.add(&box, 0.03, btVector3(i, 0, 5));
  bare.add(&box, 0.03, btVector3(0, 3, 0.03));  // resting on the slab
  for (int k = 0; k < 10; ++k) bare.world.stepSimulation(1e-3, 0);
  return bare.solver.bodies;
}

}  // namespace

TEST(FlightWorld, HandsTheSolverOnlyTheBodiesInContact) {
  // GIVEN ten boxes in the air, apart, and one resting on the ground
  // WHEN ten steps are taken in Bullet's world and in the simulator's
  // THEN Bullet's solver is handed all eleven every step, ours only the one in contact (the others
  // get their velocity update directly: the test above checks that it is the solver's, bit for bit)
  EXPECT_EQ(bodies_solved<btDiscreteDynamicsWorld>(), 110);
  EXPECT_EQ(bodies_solved<FlightDynamicsWorld>(), 10);
}

TEST(FlightWorld, TheCcdBodyIsStoppedByTheWallItWouldOtherwiseTunnelThrough) {
  // The scene above exercises CCD: with a CCD threshold the ball stays before the wall's face
  // (x = 4.99), without one it passes through. (Its predictive contacts, which this world runs
  // for CCD bodies only, are what the bit-for-bit comparison above checks.)
  const auto ball_x = [](const std::vector<double>& trace) { return trace[trace.size() - 18 + 3]; };
  EXPECT_LT(ball_x(bullet_scene_trace<FlightDynamicsWorld>(true, 100)), 4.99);
  EXPECT_GT(ball_x(bullet_scene_trace<FlightDynamicsWorld>(false, 100)), 5.01);
}
