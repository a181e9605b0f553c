// Scene loading: a good scene loads; each kind of bad input is one line naming file, line,
// column and field.
#include <gtest/gtest.h>

#include <regex>

#include "config/yaml_map.hpp"
#include "engine/scene.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

const char* kGood = R"(name: t
duration: 2.0
world: {physics_hz: 1000, gravity: 9.81, wind: {velocity: [1, 0, 0]}}
drones:
  - name: a
    model: seed_quad
    position: [0, 0, 1]
  - name: b
    model: crazyflie
    position: [1, 0, 1]
    controller: {type: cascaded, gains: {kp: [1, 1, 2]}}
events:
  - {t: 1.0, drone: a, push: {force: [1, 0, 0], duration: 0.1}}
  - {t: 0.5, drone: b, target: [0, 0, 2]}
)";

/// Loads `text` as a scene (beside a copy of assets/) and returns the error message.
std::string error_of(const std::string& text, const std::string& file = "scene.yaml") {
  test::TempDir dir("scene");
  const std::string path = dir.write(file, text);
  try {
    load_scene(path);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    // Always "FILE:LINE:COL: FIELD: what", on one line.
    EXPECT_TRUE(std::regex_search(msg, std::regex("^" + std::regex_replace(path, std::regex("[.]"), "\\.") + ":[0-9]+:[0-9]+: [^:]+: .+$")))
        << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return {};
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST(SceneLoading, GoodSceneLoads) {
  test::TempDir dir("good");
  const Scene s = load_scene(dir.write("s.yaml", kGood));
  ASSERT_EQ(s.drones.size(), 2u);
  EXPECT_EQ(s.drones[1].model->name, "crazyflie");
  EXPECT_EQ(s.drones[1].controller.position.kp, Eigen::Vector3d(1, 1, 2));
  EXPECT_EQ(s.drones[0].target, Eigen::Vector3d(0, 0, 1));
  // Events are sorted by time.
  EXPECT_EQ(s.events[0].kind, EventDesc::Kind::target);
  EXPECT_EQ(s.events[1].tick, 1000);
}

TEST(SceneLoading, EveryShippedSceneLoads) {
  for (const auto& entry : std::filesystem::directory_iterator(test::source_path("scenes"))) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scene(entry.path().string())) << entry.path();
  }
}

TEST(SceneLoading, UnknownKey) {
  const std::string m = error_of(replace(kGood, "    position: [0, 0, 1]", "    positon: [0, 0, 1]"));
  EXPECT_NE(m.find(":7:5: drones[0].positon: unknown key (did you mean 'position'?)"), std::string::npos) << m;
}

TEST(SceneLoading, WrongType) {
  const std::string m = error_of(replace(kGood, "duration: 2.0", "duration: soon"));
  EXPECT_NE(m.find(":2:11: duration: expected a number"), std::string::npos) << m;
  const std::string v = error_of(replace(kGood, "position: [1, 0, 1]", "position: [1, 0]"));
  EXPECT_NE(v.find(":10:15: drones[1].position: expected a list of 3 numbers"), std::string::npos) << v;
}

TEST(SceneLoading, NaNAndInfinity) {
  const std::string n = error_of(replace(kGood, "velocity: [1, 0, 0]", "velocity: [.nan, 0, 0]"));
  EXPECT_NE(n.find(":3:60: world.wind.velocity[0]: must be finite"), std::string::npos) << n;
  const std::string i = error_of(replace(kGood, "gravity: 9.81", "gravity: .inf"));
  EXPECT_NE(i.find(":3:36: world.gravity: must be finite"), std::string::npos) << i;
}

TEST(SceneLoading, NegativeMassInTheModel) {
  test::TempDir dir("mass");
  std::string model = test::read_file(test::source_path("assets/drones/seed_quad.yaml"));
  model = replace(model, "mass: 1.0 ", "mass: -1.0 ");
  const std::string model_path = dir.write("neg.yaml", model);
  const std::string scene = dir.write("s.yaml", replace(kGood, "model: seed_quad", "model: neg.yaml"));
  try {
    load_scene(scene);
    FAIL();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(model_path + ":6:7: mass: must be positive", 0), 0u) << msg;
  }
}

TEST(SceneLoading, NonPositiveRate) {
  const std::string m = error_of(replace(kGood, "physics_hz: 1000", "physics_hz: 0"));
  EXPECT_NE(m.find(":3:21: world.physics_hz: must be positive"), std::string::npos) << m;
  const std::string c = error_of(replace(kGood, "{type: cascaded,", "{type: cascaded, rate_hz: -5,"));
  EXPECT_NE(c.find("drones[1].controller.rate_hz: must be positive"), std::string::npos) << c;
  const std::string d = error_of(replace(kGood, "{type: cascaded,", "{type: cascaded, rate_hz: 300,"));
  EXPECT_NE(d.find("must divide"), std::string::npos) << d;
}

TEST(SceneLoading, UnknownModel) {
  const std::string m = error_of(replace(kGood, "model: crazyflie", "model: crazyfly"));
  EXPECT_NE(m.find(":9:12: drones[1].model: unknown model 'crazyfly'"), std::string::npos) << m;
}

TEST(SceneLoading, UnknownDroneName) {
  const std::string m = error_of(replace(kGood, "drone: a,", "drone: z,"));
  EXPECT_NE(m.find(":13:21: events[0].drone: no drone named 'z'"), std::string::npos) << m;
}

TEST(SceneLoading, UnknownControllerType) {
  const std::string m = error_of(replace(kGood, "type: cascaded", "type: magic"));
  EXPECT_NE(m.find(":11:24: drones[1].controller.type: unknown controller 'magic'"), std::string::npos) << m;
}

TEST(SceneLoading, UnreadableFile) {
  try {
    load_scene("/nonexistent/dir/scene.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/dir/scene.yaml:1:1: file: cannot read: No such file or directory");
  }
  // A directory is not a readable scene either.
  test::TempDir dir("unreadable");
  EXPECT_THROW(load_scene(dir.str()), InputError);
}

TEST(SceneLoading, YamlSyntaxError) {
  const std::string m = error_of("name: x\ndrones: [ {name: a\n");
  EXPECT_NE(m.find(": yaml: "), std::string::npos) << m;
}

TEST(SceneLoading, MissingRequiredField) {
  const std::string m = error_of("name: x\n");
  EXPECT_NE(m.find(":1:1: drones: required field is missing"), std::string::npos) << m;
}

// Every section rejects a key no reader asks about, with the nearest valid key: the readers'
// questions are the format, so there is no separate list to fall out of step.
TEST(SceneLoading, EverySectionNamesTheNearestValidKeyForATypo) {
  const struct {
    const char* from;
    const char* to;
    const char* expect;
  } cases[] = {
      {"duration: 2.0", "duraton: 2.0", "duraton: unknown key (did you mean 'duration'?)"},
      {"gravity: 9.81", "gravty: 9.81", "world.gravty: unknown key (did you mean 'gravity'?)"},
      {"velocity: [1, 0, 0]", "velocty: [1, 0, 0]", "world.wind.velocty: unknown key (did you mean 'velocity'?)"},
      {"    position: [0, 0, 1]", "    positon: [0, 0, 1]", "drones[0].positon: unknown key (did you mean 'position'?)"},
      {"    model: seed_quad\n", "    model: seed_quad\n    colour: [1, 0, 0]\n", "drones[0].colour: unknown key (did you mean 'color'?)"},
  };
  for (const auto& c : cases) {
    const std::string m = error_of(replace(kGood, c.from, c.to));
    EXPECT_NE(m.find(c.expect), std::string::npos) << c.to << " -> " << m;
  }
  // Nested blocks: a controller's gains, an event's push, the camera.
  const std::string g = error_of(replace(kGood, "gains: {kp:", "gains: {kpp:"));
  EXPECT_NE(g.find("drones[1].controller.gains.kpp: unknown key (did you mean 'kp'?)"), std::string::npos) << g;
  const std::string e = error_of(replace(kGood, "duration: 0.1}", "duraton: 0.1}"));
  EXPECT_NE(e.find("events[0].push.duraton: unknown key (did you mean 'duration'?)"), std::string::npos) << e;
  const std::string cam = error_of(std::string(kGood) + "camera: {mode: orbit, fov: 40}\n");
  EXPECT_NE(cam.find("camera.fov: unknown key (expected one of:"), std::string::npos) << cam;
}

TEST(YamlMapNearest, EditDistanceWithinAThirdOfTheWord) {
  using dronesim::nearest;
  EXPECT_EQ(nearest("positon", {"name", "position", "model"}), "position");
  EXPECT_EQ(nearest("kpp", {"kp", "ki", "kd"}), "kp");
  EXPECT_EQ(nearest("mass", {"name", "model"}), "");  // 2 edits from name: more than a third of 4
  EXPECT_EQ(nearest("turbulance", {"turbulence", "turbulence_tau"}), "turbulence");
}

namespace {
Scene load_text(const std::string& text) {
  test::TempDir dir("groups");
  return load_scene(dir.write("scene.yaml", text));
}
}  // namespace

TEST(Groups, GenerateNamedDronesAtTheirLayoutSlots) {
  const Scene s = load_text(R"(name: g
groups:
  - {name: grid, count: 5, model: crazyflie, layout: grid, spacing: 2.0, altitude: 1.0}
  - {name: ring, count: 8, model: crazyflie, layout: circle, radius: 3.0, center: [20, 0, 0], altitude: 2.0}
  - {name: coil, count: 4, model: crazyflie, layout: helix, radius: 2.0, rise: 0.5, per_turn: 4, center: [-20, 0, 0]}
  - {name: word, count: 3, model: crazyflie, layout: points, points: [[0, 0, 0], [0.5, 0, 0.5], [1, 0, 0]], center: [0, 20, 0]}
  - name: cloud
    count: 6
    model: crazyflie
    layout: random
    box: {min: [-2, -2, 0], max: [2, 2, 1]}
    spacing: 0.8
    seed: 4
    center: [0, -20, 0]
    overrides: {2: {color: [1, 0, 0]}}
)");
  ASSERT_EQ(s.drones.size(), 5u + 8u + 4u + 3u + 6u);
  EXPECT_EQ(s.drones[0].name, "grid_000");
  EXPECT_EQ(s.drones[4].name, "grid_004");
  // 5 on a 3-wide grid, centred: rows y = -1, +1; columns x = -2, 0, 2.
  EXPECT_LT((s.drones[0].init.p_W - Eigen::Vector3d(-2, -1, 1)).norm(), 1e-12);
  EXPECT_LT((s.drones[4].init.p_W - Eigen::Vector3d(0, 1, 1)).norm(), 1e-12);
  for (std::size_t i = 5; i < 13; ++i) {
    EXPECT_NEAR((s.drones[i].init.p_W - Eigen::Vector3d(20, 0, 2)).norm(), 3.0, 1e-12) << s.drones[i].name;
  }
  EXPECT_NEAR(s.drones[16].init.p_W.z() - s.drones[13].init.p_W.z(), 1.5, 1e-12);    // 0.5 m a drone
  EXPECT_LT((s.drones[18].init.p_W - Eigen::Vector3d(0.5, 20, 1.5)).norm(), 1e-12);  // altitude 1 by default
  for (std::size_t i = 20; i < 26; ++i) {
    for (std::size_t j = i + 1; j < 26; ++j) EXPECT_GE((s.drones[i].init.p_W - s.drones[j].init.p_W).norm(), 0.8);
    const Eigen::Vector3d local = s.drones[i].init.p_W - Eigen::Vector3d(0, -20, 1);
    EXPECT_TRUE((local.array() >= Eigen::Array3d(-2, -2, 0)).all() && (local.array() <= Eigen::Array3d(2, 2, 1)).all());
  }
  EXPECT_EQ(s.drones[22].color, Eigen::Vector3d(1, 0, 0));  // cloud_002, overridden
  EXPECT_NE(s.drones[21].color, Eigen::Vector3d(1, 0, 0));
  // The same seed, the same cloud.
  const Scene again = load_text(R"(name: g
groups:
  - {name: cloud, count: 6, model: crazyflie, layout: random, box: {min: [-2, -2, 0], max: [2, 2, 1]}, spacing: 0.8, seed: 4}
)");
  EXPECT_EQ(again.drones[3].init.p_W + Eigen::Vector3d(0, -20, 0), s.drones[23].init.p_W);
}

TEST(Groups, BadGroupsAreOneLineErrors) {
  EXPECT_NE(
      error_of("name: g\ngroups:\n  - {name: w, count: 2, model: crazyflie, layout: points, points: [[0, 0, 0], [1, 0, 0], [2, 0, 0]]}\n")
          .find("groups[0].points: gives 3 points for count 2"),
      std::string::npos);
  // The layout's list itself absent (found by the fuzzer: it threw YAML::InvalidNode, not an
  // InputError), in a group and in a formation event.
  EXPECT_NE(error_of("name: g\ngroups:\n  - {name: w, count: 2, model: crazyflie, layout: points}\n")
                .find("groups[0].points: expected a list of at least 2 points"),
            std::string::npos);
  EXPECT_NE(error_of("name: g\ngroups:\n  - {name: w, count: 2, model: crazyflie}\n"
                     "events:\n  - {t: 1, group: w, formation: {layout: points, pionts: [[0, 0, 1], [1, 0, 1]]}}\n")
                .find("points: expected a list of at least 2 points"),
            std::string::npos);
  EXPECT_NE(error_of("name: g\ngroups:\n  - {name: w, count: 2, model: crazyflie, layout: spiral}\n").find("unknown layout 'spiral'"),
            std::string::npos);
  EXPECT_NE(error_of("name: g\ngroups:\n  - {name: w, count: 2, model: crazyflie, spacng: 2}\n")
                .find("groups[0].spacng: unknown key (did you mean 'spacing'?)"),
            std::string::npos);
  EXPECT_NE(error_of("name: g\ngroups:\n  - {name: w, count: 3, model: crazyflie, spacing: 0.01}\n").find("overlaps drone 'w_000'"),
            std::string::npos);
  EXPECT_NE(
      error_of("name: g\ngroups:\n  - {name: w, count: 40, model: crazyflie, layout: random, box: {min: [0, 0, 0], max: [1, 1, 0]}}\n")
          .find("too small for 40 drones"),
      std::string::npos);
  EXPECT_NE(
      error_of("name: g\ngroups:\n  - {name: w, count: 2, model: crazyflie, overrides: {5: {yaw: 1}}}\n").find("'5' is not a drone index"),
      std::string::npos);
}

// A start far beyond any field (a fuzzed scene gave x = 3e112, which overflowed the overlap
// grid's cell index) is refused where it was given.
TEST(Scene, StartsFartherThan1e6MAreRefused) {
  EXPECT_NE(error_of("name: f\ndrones:\n  - {name: a, model: crazyflie, position: [3e112, 0, 1]}\n")
                .find(":3:43: drones[0].position: farther than 1e6 m from the origin"),
            std::string::npos);
  EXPECT_EQ(load_text("name: f\ndrones:\n  - {name: a, model: crazyflie, position: [-1e6, 0, 1]}\n").drones.size(), 1u);
}

// Formation changes cost n^3 (the assignment): refused past 2000 drones, and past four such
// changes' worth of work, before any matrix is built (a fuzzed scene once asked for 1e6).
TEST(Groups, FormationChangesOfHugeGroupsAreRefusedUpFront) {
  const auto scene = [](int count, int changes) {
    std::string text = "name: g\ngroups:\n  - {name: w, count: " + std::to_string(count) +
                       ", model: crazyflie, layout: grid, spacing: 1.0, altitude: 2}\nevents:\n";
    for (int k = 0; k < changes; ++k) {
      text += "  - {t: " + std::to_string(k + 1) + ", group: w, formation: {layout: circle, radius: 400, transit: 0.5}}\n";
    }
    return text;
  };
  EXPECT_NE(error_of(scene(2001, 1)).find(":5:19: events[0].group: formation changes are for groups of at most 2000 drones"),
            std::string::npos);
  EXPECT_EQ(load_text(scene(20, 2)).drones.size(), 20u);
  EXPECT_NE(error_of(scene(2000, 5)).find("events[4].formation: the scene's formation changes add up to more than"), std::string::npos);
}

TEST(Groups, ErrorsInAGroupsSharedKeysPointAtTheGroupsLine) {
  // The group's key the drone's copy came from (line 6, its value), not 1:1 of a generated drone.
  const std::string gains = error_of("name: g\ngroups:\n  - name: w\n    count: 3\n    model: crazyflie\n    controller: {gains: {kp: [1, 1, -5]}}\n");
  EXPECT_NE(gains.find(":6:17: groups[0].drone[0].controller.gains.kp: "), std::string::npos) << gains;
  const std::string rate = error_of("name: g\ngroups:\n  - name: w\n    count: 2\n    model: crazyflie\n"
                                    "    sensors: [{type: range, name: r, rate_hz: 5000}]\n");
  EXPECT_NE(rate.find(":6:14: groups[0].drone[0].sensors[0].rate_hz: above physics_hz"), std::string::npos) << rate;
  // A key the group made itself (the slot's position) points at the group.
  const std::string inside = error_of("name: g\nobstacles:\n  - {name: wall, shape: box, size: [1, 1, 5], position: [1, 0, 0]}\n"
                                      "groups:\n  - {name: w, count: 3, model: crazyflie, layout: line, spacing: 1, altitude: 1}\n");
  EXPECT_NE(inside.find(":5:5: groups[0].drone[2] (w_002): starts inside obstacle 'wall'"), std::string::npos) << inside;
}

TEST(Groups, AGroupsPathIsSolvedOnceAndOverridesStayTheirDronesOwn) {
  std::string path = "{type: path, waypoints: [";
  for (int i = 0; i < 60; ++i) path += std::string(i ? ", " : "") + "[" + std::to_string(i) + ", " + std::to_string(i % 7) + ", 2]";
  path += "], times: [";
  for (int i = 0; i < 60; ++i) path += std::string(i ? ", " : "") + std::to_string(i);
  path += "]}";
  const Scene s = load_text("name: g\nduration: 1\ngroups:\n  - {name: w, count: 100, model: crazyflie, layout: grid, spacing: 1, "
                            "color: [0.1, 0.2, 0.3], trajectory: " + path +
                            ", overrides: {7: {color: [0.9, 0.8, 0.7], trajectory: {type: hold, position: [0, 0, 3]}}}}\n");
  ASSERT_EQ(s.drones.size(), 100u);
  // One solve: every drone but the overridden one flies the same polynomial object.
  for (std::size_t i = 1; i < 100; ++i) {
    if (i == 7) continue;
    ASSERT_EQ(s.drones[i].trajectory->shape.get(), s.drones[0].trajectory->shape.get()) << i;
  }
  EXPECT_NE(s.drones[7].trajectory->shape.get(), s.drones[0].trajectory->shape.get());
  EXPECT_EQ(s.drones[7].color, Eigen::Vector3d(0.9, 0.8, 0.7));
  EXPECT_EQ(s.drones[6].color, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(s.drones[8].color, Eigen::Vector3d(0.1, 0.2, 0.3));
}
