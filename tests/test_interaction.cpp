// The interaction layer, headless: scripted clicks, waypoint queues, gain changes through the
// same path as the panel, refusals, and record -> replay giving identical telemetry.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>

#include "config/yaml_map.hpp"
#include "engine/runner.hpp"
#include "engine/tunable.hpp"
#include "gui/interaction.hpp"
#include "gui/pacing.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

const char* kScene = R"(
name: click_test
duration: 6
world: {physics_hz: 1000, wind: {velocity: [0.3, 0, 0]}}
drones:
  - {name: d0, model: seed_quad, position: [0, 0, 1.5]}
  - {name: d1, model: crazyflie, position: [1.5, 0, 1.0]}
camera: {mode: fixed, position: [-4, -5, 4], look_at: [0, 0, 1], fov_deg: 55}
)";

/// The world point under pixel (px, py) on the plane z = height, worked out here from the
/// camera's matrices alone: unproject the pixel at the near and far clip planes, then intersect.
Eigen::Vector3d point_under_pixel(const Camera& cam, double px, double py, double height) {
  const Eigen::Matrix4d inv = (cam.projection() * cam.view()).inverse();
  const double x = 2.0 * px / cam.width() - 1.0, y = 1.0 - 2.0 * py / cam.height();
  const Eigen::Vector4d a = inv * Eigen::Vector4d(x, y, -1.0, 1.0), b = inv * Eigen::Vector4d(x, y, 1.0, 1.0);
  const Eigen::Vector3d near = a.head<3>() / a.w(), far = b.head<3>() / b.w();
  const double s = (height - near.z()) / (far.z() - near.z());
  return near + s * (far - near);
}

Scene scene_with(const std::string& events) {
  test::TempDir dir("interaction");
  return load_scene(dir.write("s.yaml", std::string(kScene) + events));
}

struct Flight {
  std::unique_ptr<Session> session;
  std::unique_ptr<Interaction> input;
};

Flight start(const Scene& s, const SessionOptions& o = {}) {
  Flight f;
  f.session = std::make_unique<Session>(s, o);
  f.input = std::make_unique<Interaction>(*f.session, 640, 480);
  f.input->add_script(s.inputs);
  f.session->add_listener(f.input.get());
  return f;
}

}  // namespace

TEST(ScriptedClick, SendsTheSelectedDroneToThePointUnderThePixel) {
  // GIVEN a click at (263, 216) at t = 0.5 on the default 640x480 view
  const Scene s = scene_with("events:\n  - {t: 0.5, click: [263, 216]}\n");
  ASSERT_EQ(s.inputs.size(), 1u);
  Flight f = start(s);
  const Camera cam = Camera::from_scene(s.camera, take_snapshot(f.session->world()), s, 640, 480);
  const Eigen::Vector3d expected = point_under_pixel(cam, 263, 216, 1.5);  // d0's target altitude
  // WHEN it flies for 6 s
  f.session->step_until(0.501);
  // THEN the selected drone (the first) got that target at once, the other kept its own
  EXPECT_LT((f.session->world().drone(0).setpoint.p_W - expected).norm(), 1e-9);
  EXPECT_EQ(f.session->world().drone(1).setpoint.p_W, Eigen::Vector3d(1.5, 0, 1.0));
  f.session->step_until(6.0);
  EXPECT_LT((f.session->world().drone(0).quad->state().p_W - expected).norm(), 0.05);
  EXPECT_GT((expected - Eigen::Vector3d(0, 0, 1.5)).norm(), 0.5);  // the test means something
}

TEST(ScriptedClick, AClickOnAnObstacleSetsTheTargetOnItsSurface) {
  // GIVEN a box under the pixel, its top at z = 0.8 (below the drone's plane at 1.5)
  test::TempDir dir("interaction");
  const Scene s = load_scene(dir.write("s.yaml", std::string(kScene) +
                                                     "obstacles: [{name: crate, shape: box, size: [1.6, 1.6, 0.8], position: [2, -1.5, 0.4]}]\n"
                                                     "events:\n  - {t: 0.1, click: [0, 0]}\n"));
  Flight f = start(s);
  const Camera cam = Camera::from_scene(s.camera, take_snapshot(f.session->world()), s, 640, 480);
  // The pixel over the box top's centre, from the camera's matrices.
  const Eigen::Vector4d clip = cam.projection() * cam.view() * Eigen::Vector4d(2, -1.5, 0.8, 1);
  const double px = (clip.x() / clip.w() + 1.0) * 320.0, py = (1.0 - clip.y() / clip.w()) * 240.0;
  InputEvent click;
  click.kind = InputEvent::Kind::click;
  click.pixel = Eigen::Vector2d(px, py);
  EXPECT_EQ(f.input->handle(click), "");
  f.session->step();
  // THEN d0's target is on the box top, lifted by its size plus 0.1 m
  const Eigen::Vector3d t = f.session->world().drone(0).setpoint.p_W;
  EXPECT_NEAR(t.x(), 2.0, 1e-6);
  EXPECT_NEAR(t.y(), -1.5, 1e-6);
  EXPECT_NEAR(t.z(), 0.8 + 0.3 + 0.1, 1e-6);  // seed_quad's largest half extent is 0.3 m
  EXPECT_NE(f.input->note().find("crate"), std::string::npos);
}

TEST(ScriptedClick, SeveralSelectedDronesKeepTheirOffsets) {
  const Scene s = scene_with("events:\n  - {t: 0.1, select: [d0, d1]}\n  - {t: 0.2, click: [300, 260]}\n");
  Flight f = start(s);
  f.session->step_until(0.25);
  const Eigen::Vector3d t0 = f.session->world().drone(0).setpoint.p_W, t1 = f.session->world().drone(1).setpoint.p_W;
  EXPECT_LT((t1 - t0 - Eigen::Vector3d(1.5, 0, -0.5)).norm(), 1e-9);
  EXPECT_GT((t0 - Eigen::Vector3d(0, 0, 1.5)).norm(), 0.1);
}

TEST(ScriptedClick, ClickOnADroneSelectsIt) {
  Scene s = scene_with("");
  Flight f = start(s);
  const Camera cam = f.input->camera();
  const auto px = cam.project(Eigen::Vector3d(1.5, 0, 1.0));
  ASSERT_TRUE(px);
  InputEvent click;
  click.pixel = *px;
  EXPECT_EQ(f.input->handle(click), "");
  EXPECT_EQ(f.input->selection(), std::vector<std::size_t>{1});
  f.session->step();
  EXPECT_EQ(f.session->world().drone(0).setpoint.p_W, Eigen::Vector3d(0, 0, 1.5));  // no target moved
}

TEST(ScriptedClick, ShiftClickQueueIsFlownInOrder) {
  const Scene s = scene_with(
      "events:\n  - {t: 0.2, click: [263, 216]}\n  - {t: 0.2, click: [262, 183], shift: true}\n"
      "  - {t: 0.2, click: [323, 173], shift: true}\n");
  Flight f = start(s);
  f.session->step_until(0.21);
  const DroneRuntime& d = f.session->world().drone(0);
  ASSERT_EQ(d.waypoints.size(), 2u);
  const std::vector<Eigen::Vector3d> plan = {d.setpoint.p_W, d.waypoints[0], d.waypoints[1]};
  std::vector<Eigen::Vector3d> seen{plan[0]};
  while (f.session->world().time() < 14.0) {
    f.session->step();
    if (d.setpoint.p_W != seen.back()) seen.push_back(d.setpoint.p_W);
  }
  ASSERT_EQ(seen.size(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(seen[k], plan[k]) << k;
  EXPECT_LT((d.quad->state().p_W - plan[2]).norm(), 0.05);
}

TEST(ScriptedSet, GainChangeReachesTheController) {
  const Scene s = scene_with(
      "events:\n  - {t: 1.0, set: {drone: d0, field: gains.kp, value: [6.5, 6.5, 9]}}\n"
      "  - {t: 1.0, set: {drone: d1, field: type, value: lqr}}\n");
  Flight f = start(s);
  const Eigen::Vector3d before = f.session->world().drone(0).controller->config().position.kp;
  f.session->step_until(0.999);
  EXPECT_EQ(f.session->world().drone(0).controller->config().position.kp, before);
  f.session->step_until(1.001);
  EXPECT_EQ(f.session->world().drone(0).controller->config().position.kp, Eigen::Vector3d(6.5, 6.5, 9));
  EXPECT_STREQ(ctrl::to_string(f.session->world().drone(1).controller->config().type), "lqr");
  f.session->step_until(4.0);
  EXPECT_FALSE(f.session->world().drone(1).crashed);
}

TEST(PanelSet, NanOrNegativeGainIsRefusedAndTheControllerKeepsItsOld) {
  const Scene s = scene_with("");
  Flight f = start(s);
  const ctrl::ControllerConfig before = f.session->world().drone(0).controller->config();
  InputEvent e;
  e.kind = InputEvent::Kind::set;
  e.drone = "d0";
  e.field = "gains.kp";
  e.value.numbers = {std::nan(""), 6, 8};
  EXPECT_NE(f.input->handle(e).find("finite"), std::string::npos);
  e.value.numbers = {6, -1, 8};
  EXPECT_NE(f.input->handle(e).find("negative"), std::string::npos);
  e.field = "gains.tilt_limit";
  e.value.numbers = {3.0};
  EXPECT_NE(f.input->handle(e).find("at most"), std::string::npos);
  e.field = "lqr.r";
  e.value.numbers = {1, 0, 1, 1};
  EXPECT_NE(f.input->handle(e).find("positive"), std::string::npos);
  EXPECT_FALSE(f.input->last_error().empty());
  f.session->step_until(0.1);
  EXPECT_EQ(f.session->world().drone(0).controller->config().position.kp, before.position.kp);
  EXPECT_EQ(f.session->world().drone(0).controller->config().position.tilt_limit, before.position.tilt_limit);
}

TEST(PanelSet, ApproachPlansAreTunedLiveAndTheirTopMeansNone) {
  // GIVEN seed_quad (brake_accel 5 m/s^2 from its model file, no error cap, no rate feed-forward)
  const Scene s = scene_with("");
  Flight f = start(s);
  const auto gains = [&] { return f.session->world().drone(0).controller->config().position; };
  ASSERT_EQ(gains().brake_accel, 5.0);
  InputEvent e;
  e.kind = InputEvent::Kind::set;
  e.drone = "d0";
  const auto set = [&](const char* field, double v) {
    e.field = field;
    e.value.numbers = {v};
    const std::string why = f.input->handle(e);
    f.session->step();
    return why;
  };
  // WHEN each is set THEN the controller has it at the next tick, and the panel reads it back
  EXPECT_EQ(set("gains.brake_accel", 2.5), "");
  EXPECT_EQ(set("gains.max_position_error", 1.5), "");
  EXPECT_EQ(set("gains.rate_feedforward", 1.0), "");
  EXPECT_EQ(gains().brake_accel, 2.5);
  EXPECT_EQ(gains().max_position_error, 1.5);
  EXPECT_TRUE(gains().rate_feedforward);
  EXPECT_EQ(controller_field(f.session->world().drone(0).controller->config(), "gains.brake_accel").numbers, std::vector<double>{2.5});
  // the top of the range switches a plan off (infinity, the files' "none"), and reads back as the top
  EXPECT_EQ(set("gains.brake_accel", 1000.0), "");
  EXPECT_TRUE(std::isinf(gains().brake_accel));
  EXPECT_EQ(controller_field(f.session->world().drone(0).controller->config(), "gains.brake_accel").numbers, std::vector<double>{1000.0});
  // and zero, a negative or a too-large value is refused, keeping what was there
  EXPECT_NE(set("gains.max_position_error", 0.0).find("positive"), std::string::npos);
  EXPECT_NE(set("gains.brake_accel", 1001.0).find("at most"), std::string::npos);
  EXPECT_EQ(gains().max_position_error, 1.5);
  EXPECT_TRUE(std::isinf(gains().brake_accel));
}

TEST(ScriptedSet, BadScriptedValueIsABadScene) {
  try {
    scene_with("events:\n  - {t: 1.0, set: {drone: d0, field: gains.kd, value: [1, -2, 3]}}\n");
    FAIL() << "accepted a negative gain";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("events[0].set.value: must not be negative"), std::string::npos) << e.what();
  }
  EXPECT_THROW(scene_with("events:\n  - {t: 1.0, key: escape}\n"), InputError);
  EXPECT_THROW(scene_with("events:\n  - {t: 1.0, select: [nobody]}\n"), InputError);
  EXPECT_THROW(scene_with("events:\n  - {t: 1.0, set: {drone: d0, field: gains.kq, value: 1}}\n"), InputError);
}

TEST(Recording, ReplayGivesIdenticalTelemetry) {
  // GIVEN a session where a person clicks, queues, retunes, pushes, pauses and resets
  const Scene s = scene_with("");
  test::TempDir dir("replay");
  const std::string rec = dir.str() + "/rec.jsonl";
  SessionOptions o;
  o.out_dir = dir.str() + "/live";
  {
    Flight f = start(s, o);
    f.input->record_to(rec);
    f.session->step_until(0.7);
    InputEvent click;
    click.pixel = Eigen::Vector2d(410.25, 290.5);
    f.input->handle(click);
    click.shift = true;
    click.pixel = Eigen::Vector2d(300, 250);
    f.input->handle(click);
    InputEvent drag;  // the camera moves: later clicks carry the moved camera
    drag.kind = InputEvent::Kind::drag;
    drag.delta = Eigen::Vector2d(40, -10);
    f.input->handle(drag);
    f.session->step_until(1.3);
    InputEvent set;
    set.kind = InputEvent::Kind::set;
    set.drone = "d1";
    set.field = "gains.kd";
    set.value.numbers = {0.1, 0.1, 0.15};
    f.input->handle(set);
    InputEvent key;
    key.kind = InputEvent::Kind::key;
    key.key = "p";
    f.input->handle(key);
    key.key = "space";
    f.input->handle(key);
    for (int k = 0; k < 5; ++k) f.session->step();  // paused: nothing moves
    key.key = "period";
    f.input->handle(key);
    f.session->step();
    key.key = "space";
    f.input->handle(key);
    f.session->step_until(2.0);
    click.shift = false;
    click.pixel = Eigen::Vector2d(200, 300);
    f.input->handle(click);
    f.session->step_until(3.0);
    key.key = "r";
    f.input->handle(key);
    f.session->step_until(0.5);
    f.input->close_recording();
    f.session->finish();
  }
  // WHEN it is replayed headless
  long end = 0;
  const std::vector<InputEvent> events = read_recording(rec, end);
  EXPECT_GE(events.size(), 9u);
  std::unique_ptr<Interaction> replay;
  RunOptions ro;
  ro.out_dir = dir.str() + "/replay";
  ro.end_tick = end;
  ro.on_start = [&](Session& session) {
    replay = std::make_unique<Interaction>(session, 640, 480);
    replay->add_script(events);
    session.add_listener(replay.get());
  };
  run_scene(s, ro);
  // THEN the telemetry is the same, byte for byte
  const std::string live = test::read_file(dir.str() + "/live/telemetry.csv");
  EXPECT_GT(live.size(), 10000u);
  EXPECT_EQ(live, test::read_file(dir.str() + "/replay/telemetry.csv"));
}

TEST(Recording, MalformedRecordingIsBadInput) {
  test::TempDir dir("badrec");
  long end = 0;
  EXPECT_THROW(read_recording(dir.write("a.jsonl", "{\"tick\": 3}\n"), end), InputError);
  EXPECT_THROW(read_recording(dir.write("b.jsonl", "{\"dronesim_recording\": 1}\n{\"tick\": 1, \"kind\": \"warp\"}\n"), end), InputError);
  EXPECT_THROW(read_recording(dir.write("c.jsonl", "{\"dronesim_recording\": 1}\n{\"tick\": 1, \"kind\": \"key\", \"key\": \"r\"}\n"), end),
               InputError);  // no end line
}

TEST(ViewCamera, EyeStaysAboveTheGroundAndTheViewCannotBeLost) {
  // GIVEN the click scene (a ground; drones within 1.5 m, so the extent is the 5 m minimum)
  const Scene s = scene_with("");
  Flight f = start(s);
  Interaction& in = *f.input;
  ASSERT_DOUBLE_EQ(in.scene_extent(), Interaction::kMinExtent);
  const Eigen::Vector3d scene_eye = in.camera().eye();
  // WHEN the person drags the orbit far upwards (below the horizon, once the dark underside)
  InputEvent orbit;
  orbit.kind = InputEvent::Kind::drag;
  orbit.button = 1;
  orbit.delta = Eigen::Vector2d(0.0, -2000.0);
  in.handle(orbit);
  // THEN the eye stays above the ground
  EXPECT_GE(in.camera().eye().z(), Interaction::kMinEyeHeight - 1e-9);
  // WHEN they pan a long way down and sideways
  InputEvent pan = orbit;
  pan.button = 2;
  pan.delta = Eigen::Vector2d(30000.0, -30000.0);
  for (int i = 0; i < 10; ++i) in.handle(pan);
  // THEN the look-at point is on or above the ground and within four extents of the scene
  const Camera c = in.camera();
  EXPECT_GE(c.target().z(), 0.0);
  EXPECT_LE(c.target().head<2>().norm(), 4.0 * in.scene_extent() + 1e-9);
  EXPECT_GE(c.eye().z(), Interaction::kMinEyeHeight - 1e-9);
  // AND zooming out stops at 20 extents
  InputEvent wheel;
  wheel.kind = InputEvent::Kind::wheel;
  wheel.wheel = -200.0;
  in.handle(wheel);
  EXPECT_NEAR((in.camera().eye() - in.camera().target()).norm(), 20.0 * in.scene_extent(), 1e-6);
  // AND V gives the scene's camera back, F1 toggles the help
  InputEvent v;
  v.kind = InputEvent::Kind::key;
  v.key = "v";
  in.handle(v);
  EXPECT_LT((in.camera().eye() - scene_eye).norm(), 1e-12);
  EXPECT_FALSE(in.help_shown());
  v.key = "f1";
  in.handle(v);
  EXPECT_TRUE(in.help_shown());
}

TEST(ViewCamera, ZoomGoesTowardsTheCursorAndCKeyCentresOnTheSelection) {
  const Scene s = scene_with("");
  Flight f = start(s);
  Interaction& in = *f.input;
  // GIVEN the point on the look-at plane under pixel (500, 120)
  const Camera before = in.camera();
  const Eigen::Vector3d forward = (before.target() - before.eye()).normalized();
  const Ray r0 = before.ray(500, 120);
  const Eigen::Vector3d under = r0.origin + ((before.target() - r0.origin).dot(forward) / r0.dir.dot(forward)) * r0.dir;
  // WHEN the wheel zooms in two notches there
  InputEvent wheel;
  wheel.kind = InputEvent::Kind::wheel;
  wheel.wheel = 2.0;
  wheel.pixel = Eigen::Vector2d(500, 120);
  wheel.at_cursor = true;
  in.handle(wheel);
  // THEN the eye came closer by kZoomPerNotch^2 and that point is still under the same pixel
  const Camera after = in.camera();
  EXPECT_NEAR((after.eye() - after.target()).norm(), std::pow(Interaction::kZoomPerNotch, 2) * (before.eye() - before.target()).norm(),
              1e-9);
  const std::optional<Eigen::Vector2d> px = after.project(under);
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 500.0, 1e-6);
  EXPECT_NEAR(px->y(), 120.0, 1e-6);
  // AND the look-at point moved towards it (not a zoom to the centre)
  EXPECT_LT((after.target() - under).norm(), (before.target() - under).norm());
  // WHEN C is pressed with d1 selected
  InputEvent sel;
  sel.kind = InputEvent::Kind::select;
  sel.names = {"d1"};
  in.handle(sel);
  InputEvent c;
  c.kind = InputEvent::Kind::key;
  c.key = "c";
  in.handle(c);
  // THEN the view looks at d1, from the same distance
  EXPECT_LT((in.camera().target() - f.session->world().drone(1).quad->state().p_W).norm(), 1e-9);
  EXPECT_NEAR((in.camera().eye() - in.camera().target()).norm(), (after.eye() - after.target()).norm(), 1e-9);
}

TEST(Notes, AClickThatEndsATrajectoryAndAScriptThatReplacesATargetAreSaid) {
  // GIVEN d0 on a circle trajectory and a scripted target for d0 at t = 0.5 s
  const Scene s = scene_with(R"(
events:
  - {t: 0.01, drone: d0, trajectory: {type: circle, radius: 1, period: 8, loop: true}}
  - {t: 0.5, drone: d0, target: [1, 1, 1.5]}
)");
  Flight f = start(s);
  Interaction& in = *f.input;
  f.session->step_until(0.1);
  ASSERT_TRUE(f.session->world().drone(0).trajectory.has_value());
  EXPECT_TRUE(in.note().empty());
  // WHEN the person clicks the ground for d0
  InputEvent click;
  click.kind = InputEvent::Kind::click;
  click.pixel = Eigen::Vector2d(300, 300);
  ASSERT_EQ(in.handle(click), "");
  // THEN the note says the trajectory ended
  EXPECT_NE(in.note().find("ended the trajectory of d0"), std::string::npos) << in.note();
  // WHEN the scripted target lands at 0.5 s
  f.session->step_until(0.6);
  // THEN the note says the script replaced the person's target
  EXPECT_NE(in.note().find("script replaced the target you set for d0"), std::string::npos) << in.note();
}

TEST(Keys, EveryKeyOfTheTableIsHandledAndNoOtherIs) {
  // engine/input.hpp's key_table is the one list: scenes are checked against it, the window maps
  // it, the help shows it; the interaction handles each of its keys and refuses any other.
  const Scene s = scene_with("");
  Flight f = start(s);
  for (const KeyInfo& k : key_table()) {
    InputEvent e;
    e.kind = InputEvent::Kind::key;
    e.key = k.name;
    EXPECT_EQ(f.input->handle(e), "") << k.name;
    EXPECT_NE(std::string(k.label), "");
    EXPECT_NE(std::string(k.does), "");
  }
  EXPECT_EQ(known_keys().size(), key_table().size());
  InputEvent other;
  other.kind = InputEvent::Kind::key;
  other.key = "q";
  EXPECT_NE(f.input->handle(other).find("unknown key"), std::string::npos);
}

TEST(Pacing, RealTimeSpeedCapAndBudget) {
  const Scene s = scene_with("");  // 1 kHz
  Session session(s, SessionOptions{});
  double now = 0.0;
  const auto frozen = [&] { return now; };  // ticks that cost nothing
  Pacing p;
  // 20 ms of wall time at real time: 20 ticks; at half speed 10; the fraction carries over
  EXPECT_EQ(p.advance(session, 0.020, frozen), 20);
  p.speed = 0.5;
  EXPECT_EQ(p.advance(session, 0.020, frozen), 10);
  EXPECT_EQ(p.advance(session, 0.0015, frozen), 0);  // 0.75 of a tick owed ...
  EXPECT_EQ(p.advance(session, 0.0015, frozen), 1);  // ... then 1.5: one tick, half carried
  EXPECT_NEAR(p.ticks_due, 0.5, 1e-9);
  // A stalled frame (3 s) counts as kMaxFrameSeconds: no burst of ticks
  p.speed = 1.0;
  p.ticks_due = 0.0;
  EXPECT_EQ(p.advance(session, 3.0, frozen), std::lround(Pacing::kMaxFrameSeconds * 1000.0));
  // Ticks that take 1 ms of wall time each against a 50 ms budget: the frame stops at the first
  // clock look (every kClockEvery ticks) past the budget, and owes nothing after
  const auto slow = [&] { return 1e-3 * static_cast<double>(session.ticks()); };
  const long taken = p.advance(session, Pacing::kMaxFrameSeconds, slow);
  EXPECT_LT(taken, std::lround(Pacing::kMaxFrameSeconds * 1000.0));
  EXPECT_EQ(session.ticks() % Pacing::kClockEvery, 0);
  EXPECT_EQ(p.ticks_due, 0.0);
  // As fast as possible: ticks until the budget (kFastBudget) is spent, whatever the wall time
  p.as_fast_as_possible = true;
  const auto ms_per_look = [&] { return now += 1e-3; };
  const double start = now;
  const long fast = p.advance(session, 0.0, ms_per_look);
  EXPECT_NEAR(now - start, Pacing::kFastBudget, 2e-3);
  EXPECT_GT(fast, 5);
  // Paused: the world does not move, and nothing is owed
  session.submit(cmd::Pause{true});
  p.as_fast_as_possible = false;
  p.advance(session, 0.05, frozen);  // the pause lands
  const long paused_at = session.world().tick();
  EXPECT_EQ(p.advance(session, 0.05, frozen), 0);
  EXPECT_EQ(session.world().tick(), paused_at);
  EXPECT_EQ(p.ticks_due, 0.0);
}

TEST(Recording, AFifoIsRefusedBeforeItIsRead) {
  // A pipe given as a recording used to block the run for ever (reading waits for a writer):
  // recordings get the regular-file check the scenes have.
  test::TempDir dir("fifo");
  const std::string fifo = dir.str() + "/r.jsonl";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  long end = 0;
  try {
    read_recording(fifo, end);
    FAIL() << "a FIFO was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("file: not a regular file"), std::string::npos) << e.what();
  }
}
