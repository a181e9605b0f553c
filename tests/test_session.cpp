// The session and the world's command API: commands land at tick boundaries, a live controller
// change is validated (and refused without touching the running controller), the schedule
// follows a new rate, waypoints are flown in order, reset replays the start bit for bit.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/runner.hpp"
#include "engine/session.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

Scene hover_scene() {
  test::TempDir dir("session_scene");
  const std::string path = dir.write("hover.yaml", R"(
name: hover
duration: 4
world: {physics_hz: 1000, wind: {velocity: [0.5, 0, 0], turbulence: 0.3}}
seed: 7
drones:
  - {name: a, model: seed_quad, position: [0, 0, 1], target: [0, 0, 1]}
  - {name: b, model: crazyflie, position: [2, 0, 1], target: [2, 0, 1]}
)");
  // Model files are found through the source tree (DRONESIM_SOURCE_ROOT).
  return load_scene(path);
}

/// Position of a drone after `seconds`, flown by a fresh session with `before` applied at t = 0.
Eigen::Vector3d fly(const Scene& s, double seconds, const std::function<void(Session&)>& before) {
  Session session(s, {});
  if (before) before(session);
  session.step_until(seconds);
  return session.world().drone(0).quad->state().p_W;
}

}  // namespace

TEST(Session, RunIsALoopOverTheSession) {
  // GIVEN a scene WHEN run_scene and a hand-stepped session fly it THEN the telemetry agrees byte for byte.
  const Scene s = hover_scene();
  test::TempDir a("sess_a"), b("sess_b");
  RunOptions o;
  o.out_dir = a.str();
  o.duration = 1.0;
  run_scene(s, o);
  SessionOptions so;
  so.out_dir = b.str();
  Session session(s, so);
  session.step_until(1.0);
  session.finish();
  EXPECT_EQ(test::read_file(a.str() + "/telemetry.csv"), test::read_file(b.str() + "/telemetry.csv"));
}

TEST(Session, TargetCommandLandsAtTheNextTick) {
  const Scene s = hover_scene();
  Session session(s, {});
  session.step_until(0.5);
  session.submit(cmd::SetTarget{0, Eigen::Vector3d(1, 0, 1), std::nullopt});
  EXPECT_EQ(session.world().drone(0).setpoint.p_W, Eigen::Vector3d(0, 0, 1));  // queued, not applied
  session.step();
  EXPECT_EQ(session.world().drone(0).setpoint.p_W, Eigen::Vector3d(1, 0, 1));
  EXPECT_NEAR(session.world().drone(0).target_changed_at, 0.5, 1e-12);
  session.step_until(4.5);  // in 0.3 m/s turbulence
  EXPECT_LT((session.world().drone(0).quad->state().p_W - Eigen::Vector3d(1, 0, 1)).norm(), 0.1);
}

TEST(World, SetControllerRefusesBadConfigsAndKeepsTheOldController) {
  const Scene s = hover_scene();
  World w(s, 0);
  const ctrl::Controller* before = w.drone(0).controller.get();
  const Eigen::Vector3d kp = before->config().position.kp;

  ctrl::ControllerConfig nan_gain = before->config();
  nan_gain.position.kp.x() = std::nan("");
  EXPECT_NE(w.set_controller(0, nan_gain).find("finite"), std::string::npos);

  ctrl::ControllerConfig negative = before->config();
  negative.attitude_gains.k_R.y() = -1.0;
  EXPECT_NE(w.set_controller(0, negative).find("negative"), std::string::npos);

  ctrl::ControllerConfig bad_rate = before->config();
  bad_rate.rate_hz = 300.0;  // 1000 / 300 is not whole
  bad_rate.position_rate_hz = 300.0;
  EXPECT_NE(w.set_controller(0, bad_rate).find("divide"), std::string::npos);

  // An LQR that weighs nothing on the attitude modes has no stabilising solution.
  ctrl::ControllerConfig no_lqr = before->config();
  no_lqr.type = ctrl::ControllerType::lqr;
  no_lqr.lqr.q.setZero();
  EXPECT_FALSE(w.set_controller(0, no_lqr).empty());

  EXPECT_EQ(w.drone(0).controller.get(), before);
  EXPECT_EQ(w.drone(0).controller->config().position.kp, kp);
  EXPECT_EQ(w.drone(0).control_every, 2);
}

TEST(World, NewRateRecomputesTheSchedule) {
  // GIVEN a drone at 500 Hz WHEN it is switched to 250 Hz at an odd tick THEN it runs every 4 ticks, from now.
  const Scene s = hover_scene();
  World w(s, 0);
  for (int k = 0; k < 3; ++k) w.step();
  ctrl::ControllerConfig c = w.drone(0).controller->config();
  c.rate_hz = 250.0;
  c.position_rate_hz = 250.0;
  ASSERT_EQ(w.set_controller(0, c), "");
  EXPECT_EQ(w.drone(0).control_every, 4);
  EXPECT_EQ(w.tick() % w.drone(0).control_every, w.drone(0).control_phase);
  for (int k = 0; k < 2000; ++k) w.step();
  EXPECT_FALSE(w.drone(0).crashed);
  EXPECT_LT((w.drone(0).quad->state().p_W - Eigen::Vector3d(0, 0, 1)).norm(), 0.1);
}

TEST(World, SwitchingToLqrLiveHoldsHover) {
  const Scene s = hover_scene();
  World w(s, 0);
  ctrl::ControllerConfig c = w.drone(0).controller->config();
  c.type = ctrl::ControllerType::lqr;
  ASSERT_EQ(w.set_controller(0, c), "");
  w.set_target(0, Eigen::Vector3d(0.5, 0, 1.2));
  for (int k = 0; k < 6000; ++k) w.step();
  EXPECT_EQ(std::string(ctrl::to_string(w.drone(0).controller->config().type)), "lqr");
  EXPECT_LT((w.drone(0).quad->state().p_W - Eigen::Vector3d(0.5, 0, 1.2)).norm(), 0.05);
}

TEST(World, PushMovesTheDroneForItsDuration) {
  const Scene s = hover_scene();
  const Eigen::Vector3d still = fly(s, 0.5, {});
  const Eigen::Vector3d pushed = fly(s, 0.5, [](Session& ss) { ss.submit(cmd::Push{0, Eigen::Vector3d(0, 10, 0), 0.2}); });
  // 10 N on 1 kg for 0.2 s is 2 N s, and the controller brakes it: well off to +y, not to -y.
  EXPECT_GT(pushed.y() - still.y(), 0.15);
}

TEST(World, WaypointsAreFlownInOrder) {
  const Scene s = hover_scene();
  Session session(s, {});
  session.submit(cmd::SetTarget{0, Eigen::Vector3d(1, 0, 1), std::nullopt});
  session.submit(cmd::AppendWaypoint{0, Eigen::Vector3d(1, 1, 1)});
  session.submit(cmd::AppendWaypoint{0, Eigen::Vector3d(0, 1, 1.5)});
  std::vector<Eigen::Vector3d> seen;
  for (int k = 0; k < 12000; ++k) {
    session.step();
    const Eigen::Vector3d r = session.world().drone(0).setpoint.p_W;
    if (seen.empty() || seen.back() != r) seen.push_back(r);
  }
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[1], Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(seen[2], Eigen::Vector3d(0, 1, 1.5));
  EXPECT_LT((session.world().drone(0).quad->state().p_W - seen[2]).norm(), 0.05);
}

TEST(Session, ResetReplaysTheStartBitForBitAndKeepsGains) {
  // GIVEN turbulence (random) WHEN a session is reset after 1 s THEN the next second is the first again.
  const Scene s = hover_scene();
  Session session(s, {});
  ctrl::ControllerConfig c = session.world().drone(1).controller->config();
  session.step_until(1.0);
  const Eigen::Vector3d at_one = session.world().drone(0).quad->state().p_W;
  c.position.kp *= 1.5;
  session.submit(cmd::SetController{1, c});
  session.submit(cmd::Reset{});
  session.step();
  EXPECT_EQ(session.world().tick(), 1);
  session.step_until(1.0);
  EXPECT_EQ(session.world().drone(0).quad->state().p_W, at_one);
  EXPECT_EQ(session.world().drone(1).controller->config().position.kp, c.position.kp);
  EXPECT_EQ(session.ticks(), 2000);
}

TEST(Session, ResetStartsTheTelemetryAndSummaryAgain) {
  // GIVEN a session writing telemetry WHEN it is reset after 1 s and flies 0.5 s more THEN its
  // files are those of a fresh 0.5 s session: one run per file, the time column never going back.
  const Scene s = hover_scene();
  test::TempDir a("reset_a"), b("reset_b");
  SessionOptions so;
  so.out_dir = a.str();
  Session reset(s, so);
  reset.step_until(1.0);
  reset.submit(cmd::Reset{});
  reset.step();
  reset.step_until(0.5);
  const RunSummary after_reset = reset.summary();
  reset.finish();
  so.out_dir = b.str();
  Session fresh(s, so);
  fresh.step_until(0.5);
  const RunSummary first = fresh.summary();
  fresh.finish();
  const std::string rows = test::read_file(a.str() + "/telemetry.csv");
  EXPECT_EQ(rows, test::read_file(b.str() + "/telemetry.csv"));
  EXPECT_EQ(rows.find("\n1,"), std::string::npos);  // no row from t = 1 s, before the reset
  EXPECT_EQ(after_reset.swarm.min_separation_m, first.swarm.min_separation_m);
  EXPECT_EQ(after_reset.drones[0].tracking.max_error, first.drones[0].tracking.max_error);
  // AND the reset said that the files started again (the window shows it; it was silent)
  ASSERT_EQ(reset.messages().size(), 1u);
  EXPECT_NE(reset.messages()[0].find("telemetry.csv starts again"), std::string::npos) << reset.messages()[0];
  EXPECT_TRUE(fresh.messages().empty());
}

TEST(Session, PauseStopsTimeAndSingleStepAdvancesOneTick) {
  const Scene s = hover_scene();
  Session session(s, {});
  session.submit(cmd::Pause{true});
  EXPECT_FALSE(session.step());
  EXPECT_EQ(session.world().tick(), 0);
  session.submit(cmd::SingleStep{});
  EXPECT_TRUE(session.step());
  EXPECT_FALSE(session.step());
  EXPECT_EQ(session.world().tick(), 1);
  session.submit(cmd::Pause{false});
  EXPECT_TRUE(session.step());
}

TEST(Session, RefusedLiveChangeIsReported) {
  const Scene s = hover_scene();
  Session session(s, {});
  ctrl::ControllerConfig c = session.world().drone(0).controller->config();
  c.rate_hz = 333.0;
  session.submit(cmd::SetController{0, c});
  session.step();
  ASSERT_EQ(session.messages().size(), 1u);
  EXPECT_NE(session.messages()[0].find("a: controller kept"), std::string::npos);
}
