// The default tuning of each model against the flight targets (issue 10), in the Bullet world:
// a 1 m step (x and z) and a push worth 3 m/s, each without and with a 1.5 m/s steady side wind:
//   overshoot <= 10 %; 2 % settling <= 2.5 s (seed_quad) or 2 s (crazyflie);
//   within 1 cm of the target 4 s after the step; back within 2 cm 3 s after the push ends.
// tools/tune.py flies the same cases from the command line, for sweeps.
#include <gtest/gtest.h>

#include "engine/runner.hpp"
#include "gui/interaction.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

struct Case {
  std::string model;
  double mass;
  double settling_limit;
};

Scene make(const Case& c, const std::string& event, bool wind) {
  test::TempDir dir("quality");
  return load_scene(dir.write("s.yaml", "name: q\nduration: 12\nworld: {physics_hz: 1000, wind: {velocity: [0, " +
                                            std::string(wind ? "1.5" : "0") + ", 0]}}\ndrones:\n  - {name: d, model: " + c.model +
                                            ", position: [0, 0, 2]}\nevents:\n  - " + event + "\n"));
}

/// Flies the scene; returns the summary and the position error at time t_probe.
std::pair<DroneSummary, double> fly(const Scene& s, double t_probe) {
  Session session(s, {});
  session.step_until(t_probe);
  const DroneRuntime& d = session.world().drone(0);
  const double probe = (d.quad->state().p_W - d.setpoint.p_W).norm();
  session.step_until(s.duration);
  return {session.summary().drones[0], probe};
}

class FlightQuality : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(FlightQuality, StepsSettleFastWithoutOvershoot) {
  const Case& c = GetParam();
  for (const char* step : {"{t: 5.0, drone: d, target: [1, 0, 2]}", "{t: 5.0, drone: d, target: [0, 0, 3]}"}) {
    for (bool wind : {false, true}) {
      const auto [summary, error_4s_after] = fly(make(c, step, wind), 9.0);
      SCOPED_TRACE(c.model + " " + step + (wind ? " in wind" : " calm"));
      EXPECT_FALSE(summary.crashed);
      EXPECT_LE(summary.step.overshoot_pct, 10.0);
      EXPECT_LE(summary.step.settling_time_s, c.settling_limit);  // NaN (never settled) fails too
      EXPECT_LE(error_4s_after, 0.01);
    }
  }
}

TEST_P(FlightQuality, PushWorthThreeMetresPerSecondIsRecovered) {
  const Case& c = GetParam();
  const double force = c.mass * 3.0 / 0.3;  // 3 m/s of momentum over 0.3 s
  for (bool wind : {false, true}) {
    const std::string push = "{t: 5.0, drone: d, push: {force: [" + std::to_string(force) + ", 0, 0], duration: 0.3}}";
    const auto [summary, error_3s_after] = fly(make(c, push, wind), 5.3 + 3.0);
    SCOPED_TRACE(c.model + (wind ? " in wind" : " calm"));
    EXPECT_GT(summary.tracking.max_error, 0.2);  // the push moved it
    EXPECT_LE(error_3s_after, 0.02);
  }
}

TEST_P(FlightQuality, FarTargetsAreReachedWithoutOvershoot) {
  // A click 4 m or 8 m away: the approach is planned for the model's brake_accel, so the drone
  // arrives without the overshoot of a PD braking as hard as it can (measured without the plan:
  // seed_quad 10.9 % at 4 m and 17.7 % at 8 m, Crazyflie 23.6 % at 4 m; with it all at most 1.1 %).
  const Case& c = GetParam();
  for (const char* step : {"{t: 5.0, drone: d, target: [4, 0, 2]}", "{t: 5.0, drone: d, target: [8, 0, 2]}"}) {
    const auto [summary, error_7s_after] = fly(make(c, step, false), 12.0);
    SCOPED_TRACE(c.model + " " + step);
    EXPECT_FALSE(summary.crashed);
    EXPECT_LE(summary.step.overshoot_pct, 3.0);
    EXPECT_LE(summary.step.settling_time_s, 3.5);
    EXPECT_LE(error_7s_after, 0.01);
  }
}

namespace {

/// Flies the scene to its end; returns the summary, the largest |z - z_ref| from t_from on, and
/// the position error at t_probe.
struct Excursion {
  DroneSummary summary;
  double max_dz = 0.0;
  double probe = 0.0;
  double final_rate = 0.0;  ///< |w_B| at the end, rad/s
};

Excursion fly_tracking_altitude(const Scene& s, double t_from, double t_probe, std::size_t drone = 0) {
  Excursion out;
  Session session(s, {});
  const DroneRuntime& d = session.world().drone(drone);
  while (session.world().time() < s.duration - 1e-9 && session.step()) {
    const double t = session.world().time();
    const Eigen::Vector3d p = d.quad->state().p_W;
    if (t >= t_from) out.max_dz = std::max(out.max_dz, std::abs(p.z() - d.setpoint.p_W.z()));
    if (std::abs(t - t_probe) < 0.5e-3) out.probe = (p - d.setpoint.p_W).norm();
  }
  out.final_rate = d.quad->state().w_B.norm();
  out.summary = session.summary().drones[drone];
  return out;
}

}  // namespace

TEST_P(FlightQuality, FarLateralMovesHoldAltitude) {
  // Vertical priority (issue 26): a 4 m step along x and a 3.6 m diagonal keep the altitude
  // within 5 cm (measured before it: seed_quad 53 / 46 cm, Crazyflie 18 / 14, lee2010 64), calm
  // and in a 1.5 m/s side wind with 0.2 m/s turbulence, and still meet the step targets.
  const Case& c = GetParam();
  for (const char* step : {"{t: 5.0, drone: d, target: [4, 0, 2]}", "{t: 5.0, drone: d, target: [2.545584, 2.545584, 2]}"}) {
    for (bool wind : {false, true}) {
      test::TempDir dir("altitude");
      const Scene s = load_scene(dir.write("s.yaml", std::string("name: q\nduration: 12\nworld: {physics_hz: 1000, wind: {velocity: [0, ") +
                                                         (wind ? "1.5" : "0") + ", 0], turbulence: " + (wind ? "0.2" : "0") +
                                                         "}}\ndrones:\n  - {name: d, model: " + c.model +
                                                         ", position: [0, 0, 2]}\nevents:\n  - " + step + "\n"));
      const Excursion e = fly_tracking_altitude(s, 5.0, 9.0);
      SCOPED_TRACE(c.model + " " + step + (wind ? " in wind" : " calm"));
      std::printf("%s %s %s: max |z - z_ref| %.2f cm, overshoot %.2f %%, settling %.2f s\n", c.model.c_str(), step, wind ? "wind" : "calm",
                  100.0 * e.max_dz, e.summary.step.overshoot_pct, e.summary.step.settling_time_s);
      EXPECT_FALSE(e.summary.crashed);
      EXPECT_LE(e.max_dz, 0.05);
      EXPECT_GT(e.summary.tracking.max_error, 3.5);  // the move happened
      EXPECT_LE(e.summary.step.overshoot_pct, 10.0);
      EXPECT_LE(e.summary.step.settling_time_s, c.settling_limit);
      // 1 cm 4 s after the step; in turbulence the drone's hover error alone reaches 0.9 cm
      // (Crazyflie; seed_quad 0.7 cm: the largest over 25 s of hover in the same wind), so there
      // the bound is 1.5 cm.
      EXPECT_LE(e.probe, wind ? 0.015 : 0.01);
      // AND it ends still: with RotorPy's k_w the Crazyflie's attitude loop (72 ms motors) kept a
      // +-10 deg, 7 Hz pitch limit cycle after such a move (body rates +-4 rad/s)
      EXPECT_LT(e.final_rate, wind ? 0.3 : 0.02);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(DefaultGains, FlightQuality,
                         ::testing::Values(Case{"seed_quad", 1.0, 2.5}, Case{"crazyflie", 0.027, 2.0}, Case{"lee2010", 4.34, 2.5}),
                         [](const auto& param_info) { return param_info.param.model; });

// The Crazyflie's motor time constant is not settled in the literature: RotorPy gives 72 ms (our
// model's value), CrazyS 12.5 ms up and 25 ms down (assets/drones/crazyflie.yaml). The default
// gains must meet the targets on a vehicle anywhere in that range, not only on the nominal one.
class CrazyflieMotorLag : public ::testing::TestWithParam<double> {};

TEST_P(CrazyflieMotorLag, DefaultGainsMeetTheTargetsAcrossThePublishedRange) {
  const Case c{"crazyflie", 0.027, 2.0};
  const auto with_tau = [](Scene s) {
    auto m = std::make_shared<QuadrotorModel>(*s.drones[0].model);
    m->motor_tau = GetParam();
    s.drones[0].model = m;
    return s;
  };
  const auto [step, error_4s_after] = fly(with_tau(make(c, "{t: 5.0, drone: d, target: [1, 0, 2]}", false)), 9.0);
  EXPECT_LE(step.step.overshoot_pct, 10.0);
  EXPECT_LE(step.step.settling_time_s, c.settling_limit);
  EXPECT_LE(error_4s_after, 0.01);
  const std::string push = "{t: 5.0, drone: d, push: {force: [" + std::to_string(c.mass * 3.0 / 0.3) + ", 0, 0], duration: 0.3}}";
  const auto [pushed, error_3s_after] = fly(with_tau(make(c, push, false)), 8.3);
  EXPECT_GT(pushed.tracking.max_error, 0.2);
  EXPECT_LE(error_3s_after, 0.02);
}

INSTANTIATE_TEST_SUITE_P(PublishedTimeConstants, CrazyflieMotorLag, ::testing::Values(0.0125, 0.025, 0.072), [](const auto& param_info) {
  return "tau_" + std::to_string(static_cast<int>(param_info.param * 1e4 + 0.5)) + "_tenth_ms";
});

TEST(ClickDemo, AFarClickDoesNotBalloon) {
  // GIVEN the click demo (its breeze and gusts included) with a scripted click at t = 1 s on the
  // default 640x480 view, on the ground far to the right of the selected seed_quad
  std::string text = test::read_file(test::source_path("scenes/click_demo.yaml"));
  ASSERT_FALSE(text.empty());
  text += "events:\n  - {t: 1.0, click: [600, 300]}\n";
  test::TempDir dir("clickdemo");
  Scene s = load_scene(dir.write("s.yaml", text));
  s.duration = 7.0;
  // WHEN it flies
  Session session(s, {});
  Interaction input(session, 640, 480);
  input.add_script(s.inputs);
  session.add_listener(&input);
  const DroneRuntime& seed = session.world().drone(0);
  const Eigen::Vector3d start = seed.setpoint.p_W;
  double max_dz = 0.0;
  while (session.world().time() < s.duration - 1e-9 && session.step()) {
    if (session.world().time() > 1.0) max_dz = std::max(max_dz, std::abs(seed.quad->state().p_W.z() - seed.setpoint.p_W.z()));
  }
  const double moved = (seed.setpoint.p_W - start).norm();
  std::printf("click demo: target moved %.2f m, max |z - z_ref| %.2f cm\n", moved, 100.0 * max_dz);
  // THEN the click sent it far, at its own altitude, and it held that altitude within 5 cm
  EXPECT_GT(moved, 3.0);
  EXPECT_NEAR(seed.setpoint.p_W.z(), start.z(), 1e-9);
  EXPECT_LE(max_dz, 0.05);
  EXPECT_LT((seed.quad->state().p_W - seed.setpoint.p_W).norm(), 0.05);
}

TEST(LqrFlight, FarMoveIsFlownAtItsAltitude) {
  // The hover LQR sees at most LqrController::kMaxPositionError of a far error and holds the
  // vertical force through the tilt (before: a 4 m step flipped both models into the ground).
  for (const char* model : {"seed_quad", "crazyflie"}) {
    test::TempDir dir("lqrfar");
    const Scene s = load_scene(dir.write("s.yaml", std::string("name: q\nduration: 10\nworld: {physics_hz: 1000}\ndrones:\n"
                                                               "  - {name: d, model: ") +
                                                       model +
                                                       ", position: [0, 0, 2], controller: {type: lqr}}\n"
                                                       "events:\n  - {t: 1.0, drone: d, target: [4, 0, 2]}\n"));
    const Excursion e = fly_tracking_altitude(s, 1.0, 5.0);
    SCOPED_TRACE(model);
    std::printf("%s LQR 4 m step: max |z - z_ref| %.2f cm, overshoot %.2f %%, settling %.2f s\n", model, 100.0 * e.max_dz,
                e.summary.step.overshoot_pct, e.summary.step.settling_time_s);
    EXPECT_FALSE(e.summary.crashed);
    EXPECT_LE(e.max_dz, 0.05);
    EXPECT_LE(e.summary.step.overshoot_pct, 10.0);
    EXPECT_LE(e.summary.step.settling_time_s, 3.0);
    EXPECT_LE(e.probe, 0.01);
  }
}
