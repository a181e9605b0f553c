// Closed loop in the Bullet world: the lesson scenes' promises, asserted on the real simulator.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "controllers/so3.hpp"
#include "engine/runner.hpp"
#include "engine/world.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

Scene lesson(const std::string& name) { return load_scene(test::source_path("scenes/" + name + ".yaml")); }

/// Steps the world for the scene's duration, calling `each` after every step.
void fly(World& w, const std::function<void(const World&)>& each) {
  const long ticks = std::lround(w.scene().duration * w.scene().world.physics_hz);
  for (long k = 0; k < ticks; ++k) {
    w.step();
    each(w);
  }
}

double error_of(const World& w, std::size_t i) { return (w.drone(i).quad->state().p_W - w.drone(i).setpoint.p_W).norm(); }

/// Angle between body z and world z, rad.
double tilt_of(const World& w, std::size_t i) {
  return std::acos(std::clamp(w.drone(i).quad->state().q_WB.toRotationMatrix()(2, 2), -1.0, 1.0));
}

}  // namespace

TEST(ClosedLoop, GustRejectionReturnsWithinFiveCentimetresInThreeSeconds) {
  // GIVEN the lesson scene: hover at 2 m, a gust at t = 1 s
  const Scene s = lesson("gust_rejection");
  ASSERT_EQ(s.events.size(), 1u);
  const double t_gust = s.events[0].t;
  World w(s, 0);
  double peak = 0.0, worst_after = 0.0;
  // WHEN it flies
  fly(w, [&](const World& world) {
    const double e = error_of(world, 0);
    peak = std::max(peak, e);
    if (world.time() >= t_gust + 3.0) worst_after = std::max(worst_after, e);
  });
  // THEN the gust carried it about 0.5 m and 3 s later it is back within 5 cm, for good
  EXPECT_GT(peak, 0.4);
  EXPECT_LT(peak, 0.6);
  EXPECT_LT(worst_after, 0.05);
  EXPECT_FALSE(w.drone(0).crashed);
}

TEST(ClosedLoop, SteadyWindPdKeepsAnOffsetPidRemovesIt) {
  const Scene s = lesson("steady_wind");
  const int pd = s.drone_index("pd"), pid = s.drone_index("pid");
  ASSERT_GE(pd, 0);
  ASSERT_GE(pid, 0);
  ASSERT_EQ(s.drones[pd].controller.position.ki.norm(), 0.0);
  ASSERT_GT(s.drones[pid].controller.position.ki.x(), 0.0);
  World w(s, 0);
  fly(w, [](const World&) {});
  // The disturbance is the drag of the wind on a drone at rest: D v_wind (x axis of the body,
  // which stays level), balanced at steady state by K_p e alone in a PD loop.
  const double disturbance = s.drones[pd].model->drag_linear.x() * s.world.wind.velocity.x();
  const double predicted = disturbance / s.drones[pd].controller.position.kp.x();
  ASSERT_GT(predicted, 0.01);
  const double pd_offset = error_of(w, pd);
  EXPECT_NEAR(pd_offset, predicted, 0.2 * predicted);
  // The offset is downwind.
  EXPECT_GT(w.drone(pd).quad->state().p_W.x() - w.drone(pd).setpoint.p_W.x(), 0.0);
  EXPECT_LT(error_of(w, pid), 0.01);
}

TEST(ClosedLoop, AntiWindupHalvesTheOvershootAfterRelease) {
  const Scene s = lesson("windup");
  const int aw = s.drone_index("anti_windup"), naw = s.drone_index("no_anti_windup");
  ASSERT_TRUE(s.drones[aw].controller.position.anti_windup);
  ASSERT_FALSE(s.drones[naw].controller.position.anti_windup);
  const double release = s.events[0].t + s.events[0].duration;
  World w(s, 0);
  double peak_aw = -1e9, peak_naw = -1e9;
  bool held = true;
  fly(w, [&](const World& world) {
    if (world.time() < release) {
      held = held && world.drone(aw).quad->state().p_W.z() < 0.1 && world.drone(naw).quad->state().p_W.z() < 0.1;
      return;
    }
    peak_aw = std::max(peak_aw, world.drone(aw).quad->state().p_W.z() - world.drone(aw).setpoint.p_W.z());
    peak_naw = std::max(peak_naw, world.drone(naw).quad->state().p_W.z() - world.drone(naw).setpoint.p_W.z());
  });
  EXPECT_TRUE(held);  // really held on the ground
  EXPECT_GT(peak_naw, 0.2);
  EXPECT_LT(peak_aw, 0.5 * peak_naw);
  EXPECT_FALSE(w.drone(aw).crashed);
}

TEST(ClosedLoop, FlipRecoveryGeometricWithinOneDegreeInFiveSeconds) {
  const Scene s = lesson("flip_recovery");
  const int geo = s.drone_index("geometric"), eul = s.drone_index("euler");
  World w(s, 0);
  double worst_geo = 0.0;
  double last_bad_geo = 0.0, last_bad_eul = 0.0;
  fly(w, [&](const World& world) {
    const double a = world.drone(geo).controller->diagnostics().attitude_error(world.drone(geo).quad->state().q_WB);
    if (world.time() >= 5.0) worst_geo = std::max(worst_geo, std::max(a, tilt_of(world, geo) - 0.02));
    if (a > 1.0 * M_PI / 180) last_bad_geo = world.time();
    if (world.drone(eul).controller->diagnostics().attitude_error(world.drone(eul).quad->state().q_WB) > 1.0 * M_PI / 180) {
      last_bad_eul = world.time();
    }
  });
  EXPECT_LT(worst_geo, 1.0 * M_PI / 180);
  EXPECT_FALSE(w.drone(geo).crashed);
  // The Euler-angle PD takes longer from this attitude (the lesson's point, measured).
  EXPECT_GT(last_bad_eul, last_bad_geo);
}

TEST(ClosedLoop, GeometricRecoversFromNearlyInvertedAboutAnyHorizontalAxis) {
  Scene s = lesson("flip_recovery");
  s.drones.resize(1);  // the geometric one
  for (double az_deg : {0.0, 30.0, 45.0, 90.0, 135.0, 200.0, 300.0}) {
    const double az = az_deg * M_PI / 180;
    s.drones[0].init.q_WB = Eigen::AngleAxisd(178.0 * M_PI / 180, Eigen::Vector3d(std::cos(az), std::sin(az), 0));
    World w(s, 0);
    double worst = 0.0;
    fly(w, [&](const World& world) {
      if (world.time() >= 5.0) {
        worst = std::max(worst, world.drone(0).controller->diagnostics().attitude_error(world.drone(0).quad->state().q_WB));
      }
    });
    EXPECT_LT(worst, 1.0 * M_PI / 180) << "axis azimuth " << az_deg;
    EXPECT_FALSE(w.drone(0).crashed) << "axis azimuth " << az_deg;
  }
}

TEST(ClosedLoop, OpenLoopDriftsClosedLoopReturns) {
  const Scene s = lesson("open_vs_closed_loop");
  World w(s, 0);
  fly(w, [](const World&) {});
  EXPECT_GT(error_of(w, s.drone_index("open")), 1.0);
  EXPECT_LT(error_of(w, s.drone_index("closed")), 0.05);
}

TEST(ClosedLoop, PidStepReportsItsMetrics) {
  const Scene s = lesson("pid_step");
  const RunSummary r = run_scene(s, RunOptions{});
  ASSERT_EQ(r.drones.size(), 1u);
  const DroneSummary& d = r.drones[0];
  EXPECT_NEAR(d.step_time_s, 1.0, 1e-9);
  EXPECT_GT(d.step.overshoot_pct, 1.0);  // an integrator zero: some overshoot
  EXPECT_LT(d.step.overshoot_pct, 40.0);
  EXPECT_GT(d.step.rise_time_s, 0.1);
  EXPECT_LT(d.step.rise_time_s, 2.0);
  EXPECT_TRUE(std::isfinite(d.step.settling_time_s));
  EXPECT_LT(d.step.settling_time_s, s.duration - d.step_time_s);
  EXPECT_LT(d.step.steady_state_error, 0.01);
  EXPECT_NEAR(d.final_position.z(), 1.0, 0.01);
}

TEST(ClosedLoop, CrashIsInTheSummaryAndTheOthersFlyOn) {
  // One drone dropped upside down from 3 m next to the gust scene's drone.
  Scene s = lesson("gust_rejection");
  DroneDesc falling = s.drones[0];
  falling.name = "falling";
  falling.init.p_W = {3, 0, 3};
  falling.target = falling.init.p_W;
  falling.controller.type = ctrl::ControllerType::open_loop;
  falling.init.q_WB = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  s.drones.push_back(falling);
  const RunSummary r = run_scene(s, RunOptions{});
  EXPECT_TRUE(r.drones[1].crashed);
  EXPECT_GT(r.drones[1].crash_time_s, 0.0);
  EXPECT_FALSE(r.drones[0].crashed);
  EXPECT_LT(r.drones[0].tracking.final_error, 0.05);
  const auto j = to_json(r);
  EXPECT_TRUE(j["drones"][1]["crashed"].get<bool>());
  EXPECT_FALSE(j["drones"][0]["crashed"].get<bool>());
}

TEST(ClosedLoop, CrazyflieHoldsAndSteps) {
  // The second model with its default gains: a 0.5 m step in x and z.
  const Scene s = lesson("default");
  World w(s, 0);
  fly(w, [](const World&) {});
  const int cf = s.drone_index("cf");
  EXPECT_LT(error_of(w, cf), 0.05);
  EXPECT_FALSE(w.drone(cf).crashed);
}

namespace {
/// LQR seed_quad 0.5 m off its setpoint (x and z), flown for 6 s; returns the run summary.
RunSummary lqr_recovery(double gain_scale) {
  Scene s = lesson("gust_rejection");
  s.events.clear();
  s.duration = 6.0;
  DroneDesc& d = s.drones[0];
  d.controller = d.model->controller;
  d.controller.type = ctrl::ControllerType::lqr;
  d.controller.lqr.gain_scale = gain_scale;
  d.init.p_W = d.target + Eigen::Vector3d(0.5, 0.0, 0.0);
  return run_scene(s, RunOptions{});
}
}  // namespace

TEST(ClosedLoop, LqrHoverRecoversFromHalfAMetreOffset) {
  const RunSummary r = lqr_recovery(1.0);
  EXPECT_FALSE(r.drones[0].crashed);
  EXPECT_LT(r.drones[0].tracking.final_error, 0.01);
  EXPECT_EQ(r.drones[0].controller, "lqr");
  EXPECT_GT(r.drones[0].state_cost, 0.0);
  EXPECT_GT(r.drones[0].control_cost, 0.0);
}

TEST(ClosedLoop, LqrGainCostsLessThanHalfOrTripleOnTheRealSystem) {
  const auto cost = [](const RunSummary& r) { return r.drones[0].state_cost + r.drones[0].control_cost; };
  const double optimal = cost(lqr_recovery(1.0));
  const double half = cost(lqr_recovery(0.5));
  const double triple = cost(lqr_recovery(3.0));
  EXPECT_LT(optimal, half);
  EXPECT_LT(optimal, triple);
}

TEST(ClosedLoop, LqrAndPidBothTakeTheStep) {
  const Scene s = lesson("lqr_vs_pid");
  const RunSummary r = run_scene(s, RunOptions{});
  for (const auto& d : r.drones) {
    EXPECT_FALSE(d.crashed) << d.name;
    // Both settle (before the retune the PID never did: an integrator tail, 3.2 cm off at the
    // end); measured: LQR 1.61 s, 2e-5 m; PID 1.40 s, 3.8 mm.
    EXPECT_LE(d.step.settling_time_s, 2.0) << d.name;  // NaN (never settled) fails
    EXPECT_LT(d.tracking.final_error, 0.01) << d.name;
    EXPECT_LE(d.step.overshoot_pct, 10.0) << d.name;
  }
}

TEST(ClosedLoop, Lee2010VehicleWithPublishedGainsRecoversFromNearlyInverted) {
  const Scene s = lesson("lee2010_flip");
  const DroneDesc& d = s.drones[0];
  // The paper's gains, as published: k_x = 16 m, k_v = 5.6 m, k_R = 8.81, k_Omega = 2.54.
  EXPECT_NEAR(d.controller.position.kp.x(), 16 * 4.34, 1e-9);
  EXPECT_NEAR(d.controller.position.kd.x(), 5.6 * 4.34, 1e-9);
  EXPECT_NEAR(d.controller.attitude_gains.k_R.x(), 8.81, 1e-12);
  EXPECT_NEAR(d.controller.attitude_gains.k_w.x(), 2.54, 1e-12);
  World w(s, 0);
  const QuadrotorModel& m = *d.model;
  double tilt_at_3s = M_PI, worst_tilt_after = 0.0, least_thrust_after = INFINITY, highest = 0.0, last_tilted = 0.0;
  fly(w, [&](const World& world) {
    const double t = world.time(), tilt = tilt_of(world, 0);
    if (std::abs(t - 3.0) < 1e-9) tilt_at_3s = tilt;
    if (t > 3.0) {
      // once upright it climbs back to 40 m and brakes the climb (gains.brake_accel)
      worst_tilt_after = std::max(worst_tilt_after, tilt);
      least_thrust_after = std::min(least_thrust_after, m.c_f * world.drone(0).quad->mean_rotor_speeds().squaredNorm());
      highest = std::max(highest, world.drone(0).quad->state().p_W.z());
    }
    if (tilt > M_PI / 180) last_tilted = t;
  });
  EXPECT_LT(tilt_at_3s, 10.0 * M_PI / 180);  // upright again (it started at 178 deg)
  // It brakes its climb with thrust to spare, and so without tilting again: measured 6.4 deg,
  // 55 % of the weight, 6 cm above 40 m, last above 1 deg at 5.7 s (without brake_accel: 28 deg,
  // the rotors idle, 1.2 m above, 7.0 s).
  EXPECT_LT(worst_tilt_after, 10.0 * M_PI / 180);
  EXPECT_GT(least_thrust_after, 0.4 * m.mass * 9.81);
  EXPECT_LT(highest, 40.2);
  EXPECT_LT(last_tilted, 6.5);
  EXPECT_FALSE(w.drone(0).crashed);
  EXPECT_LT(error_of(w, 0), 0.01);  // and back at its setpoint by the end
}

TEST(ClosedLoop, FeedForwardTracksTheFigureEightFarBetter) {
  // scenes/figure8.yaml: one drone given v_d, a_d, j_d, its twin only the moving position. The
  // same with LQR (tilt, rate and thrust references from a_d and j_d) and on the Crazyflie.
  struct Variant {
    const char* name;
    ctrl::ControllerType type;
    const char* model;
    double amplitude;
  };
  for (const Variant& v :
       {Variant{"cascaded", ctrl::ControllerType::cascaded, "seed_quad", 2.0}, Variant{"lqr", ctrl::ControllerType::lqr, "seed_quad", 2.0},
        Variant{"crazyflie", ctrl::ControllerType::cascaded, "crazyflie", 1.0}}) {
    Scene s = lesson("figure8");
    for (DroneDesc& d : s.drones) {
      if (std::string(v.model) != d.model->name) {
        d.model = std::make_shared<const QuadrotorModel>(load_model(find_model_file(v.model, s.file)));
        d.controller = d.model->controller;
      }
      d.controller.type = v.type;
      if (v.type == ctrl::ControllerType::lqr) {
        d.lqr_design = std::make_shared<const ctrl::LqrDesign>(ctrl::design_hover_lqr(d.model->vehicle(9.81), d.controller.lqr));
      }
      d.trajectory->shape = ctrl::make_lissajous(d.init.p_W, Eigen::Vector3d(v.amplitude, v.amplitude / 2, 0), 8.0, 0.0);
    }
    const RunSummary r = run_scene(s, RunOptions{});
    const double ff = r.drones[0].tracking.rms_error, pos = r.drones[1].tracking.rms_error;
    EXPECT_FALSE(r.drones[0].crashed || r.drones[1].crashed) << v.name;
    // Measured, with the scene's 2 s ramp: 0.93 vs 69 cm (cascaded), 1.8 vs 78 cm (LQR), 0.96 vs
    // 28 cm (Crazyflie). (Without the ramp the fed-forward drones' RMS was 7.8, 6.6 and 2.6 cm,
    // nearly all of it the start, where the trajectory asked for full speed from rest.)
    EXPECT_LT(ff, 0.02 * v.amplitude) << v.name;
    EXPECT_GT(pos, 10.0 * ff) << v.name;
  }
}

TEST(ClosedLoop, ATrajectoryEventTakesOverAndATargetEventEndsIt) {
  Scene s = lesson("figure8");
  s.drones.resize(1);
  DroneDesc& d = s.drones[0];
  d.trajectory.reset();
  // At 1 s a minimum-snap path through three points; at 8 s back to a fixed target.
  EventDesc path;
  path.t = 1.0;
  path.tick = 1000;
  path.kind = EventDesc::Kind::trajectory;
  TrajectoryDesc tr;
  tr.shape =
      ctrl::make_path({d.init.p_W, d.init.p_W + Eigen::Vector3d(1, 1, 0.5), d.init.p_W + Eigen::Vector3d(2, 0, 0)}, {0.0, 2.5, 5.0}, 4);
  tr.start = 1.0;
  path.trajectory = std::make_shared<const TrajectoryDesc>(tr);
  EventDesc hold;
  hold.t = 8.0;
  hold.tick = 8000;
  hold.kind = EventDesc::Kind::target;
  hold.target = d.init.p_W;
  s.events = {path, hold};
  s.duration = 12.0;
  World w(s, 0);
  while (w.time() < 3.5 - 1e-9) w.step();
  // On the path, 2.5 s in: at its middle waypoint (the setpoint is refreshed at each control
  // step, 2 ms apart here, so it may be one step old: under 2 mm at this speed).
  EXPECT_LT((w.drone(0).setpoint.p_W - (d.init.p_W + Eigen::Vector3d(1, 1, 0.5))).norm(), 2e-3);
  EXPECT_LT((w.drone(0).quad->state().p_W - w.drone(0).setpoint.p_W).norm(), 0.1);
  while (w.time() < 12.0 - 1e-9) w.step();
  EXPECT_FALSE(w.drone(0).trajectory.has_value());
  EXPECT_LT((w.drone(0).quad->state().p_W - d.init.p_W).norm(), 0.02);
}

namespace {
/// No collisions, no crash, and the closest approach of two drones above `min_separation`, m.
void expect_safe(const RunSummary& r, double min_separation) {
  EXPECT_EQ(r.swarm.collisions, 0);
  EXPECT_TRUE(r.swarm.crashed.empty());
  ASSERT_TRUE(r.swarm.separation_found);
  EXPECT_GT(r.swarm.min_separation_m, min_separation);
}
}  // namespace

TEST(Swarm, TheCircleFormationTurnsAsOneWithoutCollisions) {
  const Scene s = lesson("swarm_circle");
  ASSERT_EQ(s.drones.size(), 16u);
  const RunSummary r = run_scene(s, RunOptions{});
  // In phase, so the slots' 1.2 m spacing holds to within the tracking error.
  expect_safe(r, 1.1);
  for (const DroneSummary& d : r.drones) {
    EXPECT_LT(d.tracking.rms_error, 0.1) << d.name;  // 0.4 m circles, fed forward
    EXPECT_LT(d.tracking.final_error, 0.03) << d.name;
  }
  const auto j = to_json(r);
  EXPECT_EQ(j["swarm"]["drones"], 16);
  EXPECT_EQ(j["swarm"]["closest_pair"].size(), 2u);
}

TEST(Swarm, AThousandHoverThroughAGust) {
  Scene s = lesson("swarm_1000");
  ASSERT_EQ(s.drones.size(), 1000u);
  s.duration = 7.0;  // the gust front (from 2 s, at 5 m/s) has crossed half the swarm by then
  const RunSummary r = run_scene(s, RunOptions{});
  expect_safe(r, 0.7);
  double worst = 0.0;
  for (const DroneSummary& d : r.drones) worst = std::max(worst, d.tracking.max_error);
  // The gust moves them (it is felt: more than 1 cm) but not into each other (1 m apart).
  EXPECT_GT(worst, 0.01);
  EXPECT_LT(worst, 0.3);
}

TEST(Swarm, ADroneThatLosesARotorFallsAndIsFlaggedTheFormationFliesOnAndMoves) {
  const Scene s = lesson("motor_failure");
  const RunSummary r = run_scene(s, RunOptions{});
  ASSERT_EQ(r.swarm.crashed, std::vector<std::string>{"q_004"});
  const DroneSummary& lost = r.drones[4];
  EXPECT_GT(lost.crash_time_s, 3.0);
  EXPECT_LT(lost.crash_time_s, 5.0);
  for (std::size_t i = 0; i < r.drones.size(); ++i) {
    if (i == 4) continue;
    // Moved with the group target at 5 s: 1.5 m along x from its slot.
    const Eigen::Vector3d want = s.drones[i].init.p_W + Eigen::Vector3d(1.5, 0, 0);
    EXPECT_LT((r.drones[i].final_position - want).norm(), 0.02) << r.drones[i].name;
  }
  EXPECT_EQ(r.swarm.collisions, 0);
}

TEST(Swarm, FormationChangesAssignSlotsAndArriveWithoutCollisions) {
  const Scene s = lesson("formation_change");
  ASSERT_EQ(s.drones.size(), 25u);
  const RunSummary r = run_scene(s, RunOptions{});
  expect_safe(r, 0.5);  // measured 0.64 m, mid-transit
  // The last formation is the word's points: each taken by exactly one drone, to 2 cm.
  std::vector<Eigen::Vector3d> points;
  for (const EventDesc& e : s.events) {
    if (e.kind == EventDesc::Kind::trajectory && e.t == 10.0) points.push_back(e.trajectory->shape->at(1e9).p);
  }
  ASSERT_EQ(points.size(), 25u);
  for (const Eigen::Vector3d& p : points) {
    int near = 0;
    for (const DroneSummary& d : r.drones) near += (d.final_position - p).norm() < 0.02 ? 1 : 0;
    EXPECT_EQ(near, 1) << p.transpose();
  }
  // The first change (grid to circle) moved no drone farther than needed in total: the
  // assignment's sum is at most that of keeping the drones' order.
  double assigned = 0.0, in_order = 0.0;
  std::vector<Eigen::Vector3d> circle;
  for (const EventDesc& e : s.events) {
    if (e.kind == EventDesc::Kind::trajectory && e.t == 2.0) {
      const Eigen::Vector3d to = e.trajectory->shape->at(1e9).p;
      assigned += (to - e.trajectory->shape->at(0.0).p).norm();
      circle.push_back(to);
    }
  }
  std::sort(circle.begin(), circle.end(), [](const auto& a, const auto& b) { return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x()); });
  for (std::size_t i = 0; i < 25; ++i) in_order += (circle[i] - s.drones[i].init.p_W).norm();
  EXPECT_LE(assigned, in_order + 1e-9);
}

TEST(Swarm, AGustFrontReachesEachDroneWhenItsPlanePassesIt) {
  test::TempDir dir("front");
  // Two drones 10 m apart along x; from 1 s a front at x = -10 m moves along +x at 5 m/s:
  // it reaches the first (x = -5) at 2 s and the second (x = 5) at 4 s.
  const Scene s = load_scene(dir.write("s.yaml", R"(name: front
duration: 6
drones:
  - {name: a, model: seed_quad, position: [-5, 0, 2]}
  - {name: b, model: seed_quad, position: [5, 0, 2]}
events:
  - {t: 1.0, wind: {velocity: [6, 0, 0], front: {direction: [1, 0, 0], speed: 5, from: -10}}}
)"));
  World w(s, 0);
  const auto moved = [&](int i) { return (w.drone(i).quad->state().p_W - s.drones[i].init.p_W).norm(); };
  while (w.time() < 3.0 - 1e-9) w.step();
  EXPECT_GT(moved(0), 0.01);  // a second into the gust
  EXPECT_LT(moved(1), 1e-3);  // still ahead of the front, in still air: hover settling only (59 um)
  while (w.time() < 5.0 - 1e-9) w.step();
  EXPECT_GT(moved(1), 0.01);
}
