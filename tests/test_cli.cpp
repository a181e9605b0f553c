// The command-line contract: outputs, exit status, one-line errors, nothing half-written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <cmath>
#include <filesystem>
#include <regex>
#include <sstream>

#include "engine/telemetry.hpp"
#include "support.hpp"

namespace {

struct Result {
  int status;
  std::string err;
};

Result run_cli(const std::string& args, const std::string& dir) {
  const std::string err_file = dir + "/stderr.txt";
  const std::string cmd = std::string(DRONESIM_BINARY) + " " + args + " >/dev/null 2>" + err_file;
  const int rc = std::system(cmd.c_str());
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, dronesim::test::read_file(err_file)};
}

}  // namespace

TEST(Cli, RunWritesTelemetryAndSummaryAsDesigned) {
  dronesim::test::TempDir dir("cli_run");
  const Result r =
      run_cli("run " + dronesim::test::source_path("scenes/default.yaml") + " --duration 2 --out " + dir.str() + "/out", dir.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = dronesim::test::read_file(dir.str() + "/out/telemetry.csv");
  EXPECT_EQ(csv.rfind("t,drone,x,y,z,vx,vy,vz,qw,qx,qy,qz,wx,wy,wz,x_ref,y_ref,z_ref,w1,w2,w3,w4", 0), 0u);
  // 2 s at 100 Hz plus the initial row, two drones, one header line.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 201);
  const auto j = nlohmann::json::parse(dronesim::test::read_file(dir.str() + "/out/summary.json"));
  for (const char* key : {"scene", "sim_time_s", "wall_time_s", "real_time_factor", "physics_hz", "drones"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 2.0);
  ASSERT_EQ(j["drones"].size(), 2u);
  for (const char* key : {"name", "final_position", "final_error_m", "rms_error_m", "max_error_m", "overshoot_pct", "settling_time_s",
                          "steady_state_error_m", "crashed", "collisions"}) {
    EXPECT_TRUE(j["drones"][0].contains(key)) << key;
  }
  // Nothing temporary left behind.
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/out/telemetry.csv.tmp"));
}

TEST(Cli, BadSceneIsOneLineAndExitStatusTwoAndNoOutput) {
  dronesim::test::TempDir dir("cli_bad");
  const std::string scene = dir.write("bad.yaml", "name: bad\ndrones:\n  - {name: a, model: seed_quad, position: [0, 0, 1], mass: 3}\n");
  const Result r = run_cli("run " + scene + " --out " + dir.str() + "/out", dir.str());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            scene +
                ":3:54: drones[0].mass: unknown key (expected one of: angular_velocity, color, controller, "
                "ground_effect, model, name, orientation, position, rotor_speed, rpy, sensors, target, trajectory, velocity, yaw)\n");
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/out"));
}

TEST(Cli, BadFlagIsExitStatusTwo) {
  dronesim::test::TempDir dir("cli_flag");
  const std::string scene = dronesim::test::source_path("scenes/default.yaml");
  const Result r = run_cli("run " + scene + " --duration -1 --out " + dir.str() + "/out", dir.str());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "command-line:1:3: --duration: must be a positive number of seconds\n");
  const Result u = run_cli("run " + scene + " --frobnicate", dir.str());
  EXPECT_EQ(u.status, 2);
  EXPECT_EQ(std::count(u.err.begin(), u.err.end(), '\n'), 1) << u.err;
  const Result missing = run_cli("run " + dir.str() + "/nope.yaml", dir.str());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("nope.yaml:1:1: file: cannot read"), std::string::npos) << missing.err;
}

TEST(Cli, UnwritableOutputIsARunTimeFailureWithNoPartialFile) {
  dronesim::test::TempDir dir("cli_unwritable");
  // A regular file where the output directory should be: cannot be created (root or not).
  dir.write("blocker", "x");
  const Result r = run_cli(
      "run " + dronesim::test::source_path("scenes/default.yaml") + " --duration 0.1 --out " + dir.str() + "/blocker/out", dir.str());
  EXPECT_EQ(r.status, 1);
  // Our own line, checked before the run (not the filesystem library's "filesystem error: ...").
  EXPECT_NE(r.err.find("dronesim: error: --out " + dir.str() + "/blocker/out: cannot create: Not a directory"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("filesystem error"), std::string::npos) << r.err;
}

TEST(Cli, FramesAreWrittenAndVideoWithoutFfmpegIsAClearError) {
  dronesim::test::TempDir dir("cli_frames");
  const std::string scene = dronesim::test::source_path("scenes/default.yaml");
  const Result r = run_cli(
      "run " + scene + " --duration 0.2 --fps 10 --size 160x120 --frames " + dir.str() + "/frames --out " + dir.str() + "/out", dir.str());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("OpenGL through"), std::string::npos) << r.err;  // vendor, renderer, version logged
  EXPECT_TRUE(std::filesystem::exists(dir.str() + "/frames/frame_000000.png"));
  EXPECT_TRUE(std::filesystem::exists(dir.str() + "/frames/frame_000002.png"));
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/frames/frame_000003.png"));
  // No ffmpeg on an empty PATH: one clear line, status 1, no video file.
  const std::string video = dir.str() + "/v.mp4";
  const std::string cmd = "PATH=/nonexistent " + std::string(DRONESIM_BINARY) + " run " + scene + " --duration 0.2 --video " + video +
                          " --out " + dir.str() + "/out3 2>" + dir.str() + "/e.txt";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  EXPECT_NE(dronesim::test::read_file(dir.str() + "/e.txt").find("--video needs ffmpeg"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/out3/telemetry.csv"));
  const Result bad = run_cli("run " + scene + " --size 12 --frames " + dir.str() + "/f2", dir.str());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--size: expected WxH"), std::string::npos) << bad.err;
}

TEST(Cli, ProgressBarOnlyOnATerminal) {
  dronesim::test::TempDir dir("cli_tty");
  const std::string run = std::string(DRONESIM_BINARY) + " run " + dronesim::test::source_path("scenes/default.yaml") +
                          " --duration 2 --out " + dir.str() + "/out";
  // Not a terminal: no progress bar, only the closing line with the real-time factor.
  ASSERT_EQ(std::system((run + " > " + dir.str() + "/plain.txt 2>&1").c_str()), 0);
  const std::string plain = dronesim::test::read_file(dir.str() + "/plain.txt");
  EXPECT_EQ(plain.find('\r'), std::string::npos) << plain;
  EXPECT_NE(plain.find("x real time"), std::string::npos) << plain;
  // On a pseudo-terminal (util-linux `script`): the bar is drawn with carriage returns.
  const std::string tty_cmd = "script -qec '" + run + "' /dev/null > " + dir.str() + "/tty.txt 2>&1";
  ASSERT_EQ(std::system(tty_cmd.c_str()), 0);
  const std::string tty = dronesim::test::read_file(dir.str() + "/tty.txt");
  EXPECT_NE(tty.find("\r["), std::string::npos) << tty;
  EXPECT_NE(tty.find("100%"), std::string::npos) << tty;
}

TEST(Cli, VideoFramesArePipedToFfmpegAndTheFileAppearsWhole) {
  // A stand-in ffmpeg on PATH that stores the raw frames it is given under the output name
  // (its last argument, quoted by dronesim): the pipe and the final rename are ours to test.
  dronesim::test::TempDir dir("cli_video");
  const std::string fake = dir.write("ffmpeg", "#!/bin/sh\nfor last; do :; done\ncat > \"$last\"\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  const std::string video = dir.str() + "/clip.mp4";
  const std::string cmd = "PATH=" + dir.str() + ":/usr/bin:/bin " + std::string(DRONESIM_BINARY) + " run " +
                          dronesim::test::source_path("scenes/default.yaml") + " --duration 0.5 --fps 10 --size 64x48 --video " + video +
                          " --out " + dir.str() + "/out 2>" + dir.str() + "/e.txt";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << dronesim::test::read_file(dir.str() + "/e.txt");
  // Frames at t = 0, 0.1, ..., 0.5: six frames of 64 x 48 RGB.
  EXPECT_EQ(std::filesystem::file_size(video), 6u * 64 * 48 * 3);
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/.part.clip.mp4"));
}

TEST(Cli, AnalyzeReportsTheLessonsAltitudeAxisAsJsonAndRejectsBadMatrices) {
  dronesim::test::TempDir dir("cli_analyze");
  const std::string json_file = dir.str() + "/a.json";
  const std::string cmd = std::string(DRONESIM_BINARY) + " analyze " + dronesim::test::source_path("scenes/analysis/altitude_axis.yaml") +
                          " --json > " + json_file;
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto j = nlohmann::json::parse(dronesim::test::read_file(json_file));
  EXPECT_EQ(j["open_loop"]["stability"], "marginally stable");
  EXPECT_TRUE(j["lqr"]["solved"].get<bool>());
  EXPECT_NEAR(j["lqr"]["K"][0][0].get<double>(), std::sqrt(10.0), 1e-9);
  EXPECT_EQ(j["lqr"]["closed_loop"]["stability"], "asymptotically stable");
  // The model path: seed_quad by name.
  const Result model = run_cli("analyze seed_quad --json", dir.str());
  EXPECT_EQ(model.status, 0) << model.err;
  const std::string bad = dir.write("bad.yaml", "A: [[1, 2], [3]]\n");
  const Result r = run_cli("analyze " + bad, dir.str());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, bad + ":1:13: A: rows must all have 2 entries\n");
}

TEST(Cli, GuiWithoutADisplayIsOneLineAndExitStatusOne) {
  dronesim::test::TempDir dir("cli_gui");
  const std::string cmd =
      "env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(DRONESIM_BINARY) + " gui --max-frames 2 >/dev/null 2>" + dir.str() + "/err.txt";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  const std::string err = dronesim::test::read_file(dir.str() + "/err.txt");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("xvfb-run"), std::string::npos) << err;
}

TEST(Cli, GuiFlagsAndReplayFilesAreCheckedLikeScenes) {
  dronesim::test::TempDir dir("cli_gui_flags");
  const std::string scene = dronesim::test::source_path("scenes/default.yaml");
  Result r = run_cli("run " + scene + " --gui-overlay --out " + dir.str() + "/o", dir.str());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("command-line:1:", 0), 0u) << r.err;
  r = run_cli("gui " + scene + " --speed 50", dir.str());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
  const std::string rec = dir.write("bad.jsonl", "{\"dronesim_recording\": 1}\n{\"tick\": 5, \"kind\": \"teleport\"}\n");
  r = run_cli("run " + scene + " --replay " + rec + " --out " + dir.str() + "/o", dir.str());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, rec + ":2:1: kind: unknown event kind 'teleport'\n");
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/o/telemetry.csv"));
}

namespace {

struct Hostile {
  const char* name;
  std::string scene;       ///< scene text, written as s.yaml ("" = the default scene file)
  std::string args;        ///< after the command
  std::string expect;      ///< in the one error line
  std::string model = {};  ///< written beside the scene as m.yaml
  /// {scene}: the scene's path, {out}: an output folder, {dir}: the test's folder.
  std::string command = "run {scene} --out {out}";
  std::string recording = {};  ///< written beside the scene as r.jsonl (for --replay {dir}/r.jsonl)
};

/// `text` with `from` replaced by `to` (once).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string with_placeholders(std::string text, const std::string& scene, const std::string& dir) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{scene}", scene}, {"{out}", dir + "/o"}, {"{dir}", dir}}) {
    for (auto at = text.find(key); at != std::string::npos; at = text.find(key)) text.replace(at, key.size(), value);
  }
  return text;
}

/// seed_quad's model file with one line replaced.
std::string seed_quad_with(const std::string& from, const std::string& to) {
  return replaced(dronesim::test::read_file(dronesim::test::source_path("assets/drones/seed_quad.yaml")), from, to);
}

std::string crowd(int n) {
  std::string s = "name: crowd\nduration: 1\ndrones:\n";
  for (int i = 0; i < n; ++i) s += "  - {name: d" + std::to_string(i) + ", model: seed_quad, position: [0, 0, 1]}\n";
  return s;
}

/// An n-state linear system, A = I.
std::string big_system(int n) {
  std::string s = "A:\n";
  for (int i = 0; i < n; ++i) {
    s += "  - [";
    for (int j = 0; j < n; ++j) s += std::string(j ? ", " : "") + (i == j ? "1" : "0");
    s += "]\n";
  }
  return s;
}

/// A path trajectory through n waypoints, 0.5 s apart, as flow-style YAML.
std::string path_of(int n) {
  std::string w, t;
  for (int i = 0; i < n; ++i) {
    w += std::string(i ? ", " : "") + "[" + std::to_string(i % 50) + ", " + std::to_string(i % 7) + ", 1]";
    t += std::string(i ? ", " : "") + std::to_string(0.5 * i);
  }
  return "{type: path, waypoints: [" + w + "], times: [" + t + "]}";
}

class HostileInput : public ::testing::TestWithParam<Hostile> {};

const std::string kGood = "name: hostile\nduration: 1\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n";
/// kGood's drone with other fields.
std::string good_drone(const std::string& fields) {
  return "name: hostile\nduration: 1\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1], " + fields + "}\n";
}
const std::string kUsesModel = "name: q\ndrones:\n  - {name: d0, model: m.yaml, position: [0, 0, 1]}\n";
const std::string kSystem = "A: [[0, 1], [0, 0]]\nB: [[0], [1]]\nQ: [1, 1]\nR: [1]\n";
const std::string kAnalyze = "analyze {scene}";
/// A recording of the default scene with these event lines (and an end line).
std::string recording(const std::string& events, long end = 100, const std::string& scene = "default") {
  return "{\"dronesim_recording\":1,\"scene\":\"" + scene + "\",\"seed\":0}\n" + events +
         "{\"kind\":\"end\",\"tick\":" + std::to_string(end) + "}\n";
}
const std::string kReplay = "run {scene} --out {out} --replay {dir}/r.jsonl";

}  // namespace

TEST_P(HostileInput, OneLineExitTwoNothingWritten) {
  const Hostile& h = GetParam();
  dronesim::test::TempDir dir("hostile");
  const std::string scene = h.scene.empty() ? dronesim::test::source_path("scenes/default.yaml") : dir.write("s.yaml", h.scene);
  if (!h.model.empty()) dir.write("m.yaml", h.model);
  if (!h.recording.empty()) dir.write("r.jsonl", h.recording);
  const auto before = std::distance(std::filesystem::directory_iterator(dir.str()), {});
  const Result r = run_cli(with_placeholders(h.command + " " + h.args, scene, dir.str()), dir.str());
  EXPECT_EQ(r.status, 2) << r.err;
  // One line, FILE:LINE:COL: FIELD: what is wrong.
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(std::regex_match(r.err, std::regex("[^\n]+:[0-9]+:[0-9]+: [^\n]+: [^\n]+\n"))) << r.err;
  EXPECT_NE(r.err.find(h.expect), std::string::npos) << r.err;
  // Nothing written: the folder holds the inputs and the captured stderr, no more.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.str()), {}), before + 1) << "something was written";
}

INSTANTIATE_TEST_SUITE_P(
    Loader, HostileInput,
    ::testing::Values(
        // Unbounded reads: refused before reading.
        Hostile{"DevZeroAsScene", "", "", "/dev/zero:1:1: file: not a regular file", {}, "run /dev/zero --out {out}"},
        Hostile{"DevZeroAsModel", "name: q\ndrones:\n  - {name: d0, model: /dev/zero, position: [0, 0, 1]}\n", "",
                "file: not a regular file"},
        Hostile{"DevZeroForAnalyze", "", "", "/dev/zero:1:1: file: not a regular file", {}, "analyze /dev/zero"},
        Hostile{"DirectoryAsScene", "", "", "file: not a regular file", {}, "run {dir} --out {out}"},
        Hostile{"OversizedScene", kGood + std::string(17 << 20, '#'), "", "file: larger than the 16 MiB limit"},
        Hostile{"OversizedSystem", kSystem + std::string(17 << 20, '#'), "", "file: larger than the 16 MiB limit", {}, kAnalyze},
        Hostile{"MissingScene", "", "", "file: cannot read", {}, "run {dir}/nope.yaml --out {out}"},
        Hostile{"MissingReplay", "", "--replay {dir}/nope.jsonl", "file: cannot read"},
        // Unbounded cost from valid-looking input: a path's solve is linear, and its size bounded.
        Hostile{"PathWithTooManyWaypoints", good_drone("trajectory: " + path_of(20001)), "",
                "trajectory.waypoints: more than 20000 waypoints in one path"},
        Hostile{"PathsTooManyWaypointsInAll",
                [] {
                  std::string s = "name: g\nduration: 1\ndrones:\n";
                  for (int i = 0; i < 6; ++i) {
                    s += "  - {name: d" + std::to_string(i) + ", model: seed_quad, position: [" + std::to_string(2 * i) +
                         ", 0, 1], trajectory: " + path_of(20000) + "}\n";
                  }
                  return s;
                }(),
                "", "the scene's paths have more than 100000 waypoints in all"},
        Hostile{"MillionDroneGroup", "name: g\nduration: 1\ngroups:\n  - {name: g, count: 1000000, model: seed_quad, layout: grid}\n", "",
                "groups[0].count: more than 100000 drones in the scene"},
        Hostile{"TooManyEvents",
                kGood + "events:\n" +
                    [] {
                      std::string e;
                      for (int i = 0; i <= 100000; ++i) e += "  - {t: 1, click: [1, 1]}\n";
                      return e;
                    }(),
                "", "events: more than 100000 events"},
        // Silently wrong values: every float-to-integer conversion is range-checked.
        Hostile{"EventAtHugeTime", kGood + "events:\n  - {t: 1e300, drone: d0, target: [0, 0, 2]}\n", "",
                "events[0].t: later than the limit"},
        Hostile{"EventAtNegativeTime", kGood + "events:\n  - {t: -1, drone: d0, target: [0, 0, 2]}\n", "",
                "events[0].t: must not be negative"},
        Hostile{"HugePush", kGood + "events:\n  - {t: 0.5, drone: d0, push: {force: [1, 0, 0], duration: 1e300}}\n", "",
                "push.duration: longer than the limit"},
        Hostile{"HugeDuration", "duration: 1e300\n" + kGood.substr(kGood.find('\n') + 1).substr(12), "", "duration: longer than the limit"},
        Hostile{"TicksOverTheLimit", replaced(kGood, "duration: 1", "duration: 1e10"), "",
                "duration: longer than the limit of 1e12 physics ticks"},
        Hostile{"FractionalSeed", kGood + "seed: 1.5\n", "", "seed: must be a whole number"},
        Hostile{"HugeSeed", kGood + "seed: 1e30\n", "", "seed: must be a whole number"},
        Hostile{"NegativeSeed", kGood + "seed: -1\n", "", "seed: must not be negative"},
        Hostile{"PhysicsRateHuge", kGood + "world: {physics_hz: 1e9}\n", "", "world.physics_hz: must be at most 1e6 Hz"},
        Hostile{"LogRateNotADivisor", kGood + "world: {log_hz: 7}\n", "", "world.log_hz: must divide physics_hz"},
        Hostile{"ControllerRateNotADivisor", good_drone("controller: {rate_hz: 333}"), "", "rate_hz"},
        Hostile{"DurationFlagTooLong", "", "--duration 1e300", "--duration: longer than the limit"},
        Hostile{"DurationFlagNaN", "", "--duration nan", "--duration: must be a positive number"},
        Hostile{"DurationFlagNegative", "", "--duration -3", "--duration: must be a positive number"},
        Hostile{"SeedFlagTooLarge", "", "--seed 99999999999999999999", "--seed: must be a whole number"},
        Hostile{"SeedFlagNotANumber", "", "--seed 12abc", "--seed: must be a whole number"},
        Hostile{"SeedFlagNegative", "", "--seed=-1", "--seed: must be a whole number"},
        Hostile{"AnalyzeHugeEntry", "A: [[-1e308]]\n", "", "A[0][0]: must be at most 1e100 in magnitude", {}, kAnalyze},
        // Silently accepted nonsense.
        Hostile{"DuplicateKey", kGood + "duration: 2\n", "", "duration: duplicate key"},
        Hostile{"DuplicateKeyInADrone", good_drone("position: [1, 1, 1]"), "", "drones[0].position: duplicate key"},
        Hostile{"DuplicateKeyInAModel", kUsesModel, "", "mass: duplicate key", seed_quad_with("mass: 1.0 ", "mass: 1.0\nmass: 2.0 ")},
        Hostile{"DuplicateDroneName", kGood + "  - {name: d0, model: seed_quad, position: [3, 0, 1]}\n", "", "drones[1].name"},
        Hostile{"StrayComma", ",\n", "", "yaml: not valid YAML here"},
        Hostile{"SecondDocument", kGood + "---\nname: other\n", "", "document: a second YAML document"},
        Hostile{"TextAfterTheEnd", kGood + "...\nname: other\n", "", "document: a second YAML document"},
        Hostile{"QuotedNumber", "name: q\nduration: \"10\"\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n", "",
                "duration: expected a number, got the quoted string '10'"},
        Hostile{"QuotedNumberInAVector", "name: q\ndrones:\n  - {name: d0, model: seed_quad, position: [0, '0', 1]}\n", "",
                "drones[0].position[1]: expected a number, got the quoted string '0'"},
        Hostile{"QuotedNumberInAModel", kUsesModel, "", "mass: expected a number, got the quoted string",
                seed_quad_with("mass: 1.0 ", "mass: \"1.0\" ")},
        Hostile{"UnknownTopLevelKey", kGood + "wrold: {}\n", "", "wrold: unknown key"},
        Hostile{"UnknownModel", "name: q\ndrones:\n  - {name: d0, model: nosuch, position: [0, 0, 1]}\n", "", "drones[0].model"},
        Hostile{"EventForAnUnknownDrone", kGood + "events:\n  - {t: 0.5, drone: nope, target: [0, 0, 2]}\n", "", "events[0].drone"},
        Hostile{"NameWithNewline", "name: q\ndrones:\n  - {name: \"a\\nb\", model: seed_quad, position: [0, 0, 1]}\n", "",
                "control characters"},
        Hostile{"NameWithNul", "name: q\ndrones:\n  - {name: \"a\\0b\", model: seed_quad, position: [0, 0, 1]}\n", "",
                "control characters"},
        Hostile{"NameWithCarriageReturn", "name: q\ndrones:\n  - {name: \"a\\rb\", model: seed_quad, position: [0, 0, 1]}\n", "",
                "control characters"},
        Hostile{"UnderTheGround", "name: q\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, -10]}\n", "",
                "drones[0].position: below the ground"},
        Hostile{"TenThousandAtOnePoint", crowd(10000), "", "drones[1].position: overlaps drone 'd0'"},
        Hostile{"TwoAFewCentimetresApart", kGood + "  - {name: d1, model: seed_quad, position: [0.03, 0, 1]}\n", "",
                "drones[1].position: overlaps drone 'd0'"},
        Hostile{"NearlySingularMixer", kUsesModel, "", "rotors: rotor layout gives a singular or nearly singular mixer",
                replaced(seed_quad_with("{position: [0.0, -0.25, 0.0], spin: 1}", "{position: [0.0, -1.0e-9, 0.0], spin: 1}"),
                         "{position: [0.0, 0.25, 0.0], spin: 1}", "{position: [0.0, 1.0e-9, 0.0], spin: 1}")},
        Hostile{"MassOffByOrders", kUsesModel, "", "mass: must be between 1 g and 1000 kg", seed_quad_with("mass: 1.0 ", "mass: 1.0e6 ")},
        Hostile{"NegativeMass", kUsesModel, "", "mass: must be positive", seed_quad_with("mass: 1.0 ", "mass: -1.0 ")},
        Hostile{"InertiaOffByOrders", kUsesModel, "", "inertia", seed_quad_with("[0.01, 0.01, 0.018]", "[1.0e4, 1.0e4, 1.8e4]")},
        Hostile{"InertiaNoRigidBodyHas", kUsesModel, "", "inertia", seed_quad_with("[0.01, 0.01, 0.018]", "[0.01, 0.01, 0.03]")},
        Hostile{"WmaxOffByOrders", kUsesModel, "", "w_max: must be at most 1e5", seed_quad_with("w_max: 800.0", "w_max: 8.0e9")},
        // Error lines stay one line: echoed text is escaped.
        Hostile{"EchoedKeyWithNewline", "name: q\n\"bad\\nkey\": 1\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n", "",
                "bad\\nkey: unknown key"},
        Hostile{"EchoedKeyWithNulThenNewline",
                "name: q\n\"bad\\0\\nkey\": 1\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n", "",
                "bad\\x00\\nkey: unknown key"},
        Hostile{"EchoedValueWithNewline", "name: q\ndrones:\n  - {name: d0, model: \"seed\\nquad\", position: [0, 0, 1]}\n", "",
                "seed\\nquad"},
        Hostile{"EchoedFlagWithNewline", "", "\"$(printf -- '--bogus\\nflag')\"", "--bogus\\nflag: unknown option"},
        // Path escape.
        Hostile{"SceneNameEscapesOut", "name: ../../x\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n", "",
                "name: must be a plain file name"},
        Hostile{"SceneNameDotDot", "name: ..\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n", "",
                "name: must be a plain file name"},
        Hostile{"SceneNameAbsolute", "name: /etc\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n", "",
                "name: must be a plain file name"},
        Hostile{"EmptyOutFlag", "", "", "--out: must not be empty", {}, "run {scene} --out ''"},
        // Runaway cost: estimated before starting, against limits a flag raises.
        Hostile{
            "WorkOverTheBudget", replaced(kGood, "duration: 1", "duration: 1e8"), "",
            "1 drones for 1e+11 ticks is 1e+11 drone-ticks (about 14 h at 0.5 us each), over the limit of 1e+10; raise it with --max-work"},
        Hostile{"WorkOverALoweredBudget", "", "--max-work 1000",
                "drones: 2 drones for 8000 ticks is 16000 drone-ticks (about 1 s at 0.5 us each), over the limit of 1000"},
        Hostile{"MemoryOverALoweredBudget", "", "--max-memory 1e6", "raise it with --max-memory"},
        Hostile{"TelemetryOverALoweredBudget", "", "--max-output 1000", "lower world.log_hz or raise the limit with --max-output"},
        Hostile{"BudgetFlagNotPositive", "", "--max-work -5", "--max-work: must be a positive number"},
        Hostile{"TuneOverTheBudget",
                replaced(kGood, "duration: 1", "duration: 1\nworld: {physics_hz: 1e6}"),
                "--max-work 1e8",
                "raise it with --max-work",
                {},
                "tune {scene}"},
        // Command-line numbers and words.
        Hostile{"SizeFlagOverflow", "", "--frames x --size 4294967312x4294967312", "--size: expected WxH"},
        Hostile{"SizeFlagJunk", "", "--frames x --size 64x64junk", "--size: expected WxH"},
        Hostile{"SizeFlagZero", "", "--frames x --size 0x0", "--size: expected WxH"},
        Hostile{"FpsAbovePhysicsRate", "", "--frames x --fps 5000", "--fps: must not exceed the scene's physics rate"},
        Hostile{"FpsWithoutAValue", "", "--fps", "command-line:1:5: --fps:"},
        Hostile{"FpsNotANumber", "", "--fps fast", "--fps: Could not convert"},
        Hostile{"VideoNotMp4", "", "--video x.avi", "--video: expected a file name ending in .mp4"},
        Hostile{"OverlayWithoutFrames", "", "--gui-overlay", "--gui-overlay: draws the panel into frames"},
        Hostile{"UnknownFlag", "", "--dur 2", "command-line:1:5: --dur: unknown option"},
        Hostile{"ExtraArgument", "", "second.yaml", "second.yaml: unexpected argument"},
        Hostile{"UnknownCommand", "", "", "command-line:1:1: runn: unknown command", {}, "runn {scene}"},
        Hostile{"NoScene", "", "", "command-line:1:1: scene: scene is required", {}, "run"},
        // Implausible values (reliability II, class 2): a string for a bool, a reaction torque per
        // thrust longer than the arm, a propeller wider than it, a wake of zero width everywhere,
        // trajectories beyond where a drone may start, a rotor stuck beyond w_max, a formation
        // under the ground.
        Hostile{"BoolGivenAsString", good_drone("ground_effect: \"yes\""), "", "ground_effect: expected true or false"},
        Hostile{"BoolGivenAsYaml11Word", good_drone("ground_effect: yes"), "", "ground_effect: expected true or false"},
        Hostile{"ReactionTorqueLongerThanTheArm", kUsesModel, "", "c_d: c_d / c_f = 100000 m", seed_quad_with("c_d: 1.0e-6", "c_d: 1.0")},
        Hostile{"PropellerWiderThanTheArm", kUsesModel, "", "prop_radius: larger than the arm",
                seed_quad_with("prop_radius: 0.1 ", "prop_radius: 100 ")},
        Hostile{
            "DownwashOfZeroWidth",
            "name: h\nworld: {downwash: {coefficients: [2267.18, 0, 0]}}\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\n",
            "", "coefficients: k2 and k3 both 0"},
        Hostile{"CircleOfATerametre", good_drone("trajectory: {type: circle, radius: 1e12, period: 5}"), "", "radius: more than 1e6 m"},
        Hostile{"HoldATerametreAway", good_drone("trajectory: {type: hold, position: [1e12, 0, 1]}"), "", "position: farther than 1e6 m"},
        Hostile{"PathWaypointFarAway", good_drone("trajectory: {type: path, waypoints: [[0, 0, 1], [1e9, 0, 1]], times: [0, 2]}"), "",
                "waypoints: a waypoint farther than 1e6 m"},
        Hostile{"RotorStuckBeyondWmax", kGood + "events:\n  - {t: 0.5, drone: d0, fault: {rotor: 1, stuck_at: 1e9}}\n", "",
                "stuck_at: beyond the model's w_max"},
        Hostile{"FormationUnderTheGround",
                "name: h\ngroups:\n  - {name: g, count: 4, model: seed_quad, layout: grid, spacing: 1, altitude: 1}\n"
                "events:\n  - {t: 1, group: g, formation: {layout: grid, spacing: 1, altitude: -5, transit: 2}}\n",
                "", "altitude: puts a slot below the ground"},
        // Replays (reliability II, class 3): ticks that go backwards or below zero, another
        // scene's recording, an end past the tick limit or over the run budget.
        Hostile{"ReplayTicksGoBackwards",
                "",
                "",
                "tick: earlier than the event before it",
                {},
                kReplay,
                recording("{\"tick\":50,\"kind\":\"key\",\"key\":\"space\"}\n{\"tick\":10,\"kind\":\"key\",\"key\":\"space\"}\n")},
        Hostile{
            "ReplayNegativeTick", "", "", "tick: negative", {}, kReplay, recording("{\"tick\":-5,\"kind\":\"key\",\"key\":\"space\"}\n")},
        Hostile{"ReplayOfAnotherScene",
                "",
                "",
                "scene: recorded on scene 'some_other_scene', not 'default'",
                {},
                kReplay,
                recording("", 100, "some_other_scene")},
        Hostile{"ReplayEndPastTheTickLimit",
                "",
                "",
                "tick: past the limit of 1e12 physics ticks",
                {},
                kReplay,
                recording("", 1000000000000000000L)},
        Hostile{"ReplayEndOverTheBudget", "", "", "--max-work", {}, kReplay, recording("", 100000000000L)},
        // Reliability III: ticks read as the numbers they are, long lines and echoes bounded.
        Hostile{"ReplayEndTickHuge", "", "", "tick: past the limit of 1e12 physics ticks", {}, kReplay,
                "{\"dronesim_recording\":1,\"scene\":\"default\"}\n{\"kind\":\"end\",\"tick\":1e300}\n"},
        Hostile{"ReplayEndTickTwoToThe64", "", "", "tick: past the limit of 1e12 physics ticks", {}, kReplay,
                "{\"dronesim_recording\":1,\"scene\":\"default\"}\n{\"kind\":\"end\",\"tick\":18446744073709551615}\n"},
        Hostile{"ReplayEndTickNegative", "", "", "tick: negative", {}, kReplay,
                "{\"dronesim_recording\":1,\"scene\":\"default\"}\n{\"kind\":\"end\",\"tick\":-10}\n"},
        Hostile{"ReplayTickNotWhole", "", "", "tick: not a whole number", {}, kReplay, recording("{\"kind\":\"key\",\"key\":\"a\",\"tick\":2.5}\n")},
        Hostile{"ReplayLineTooLong", "", "", "line: longer than 64 KiB", {}, kReplay,
                recording("{\"kind\":\"key\",\"key\":\"" + std::string(100000, 'k') + "\",\"tick\":2}\n")},
        Hostile{"ScriptedSetRateNotDividingPhysics",
                kGood + "events:\n  - {t: 0.5, set: {drone: d0, field: rate_hz, value: 333}}\n",
                "", "rate_hz 333 Hz does not divide physics_hz"},
        // 1 drone for 1000 ticks is within 20000 drone-ticks; three controller changes (each a
        // possible LQR design, 2e4 drone-ticks) are not.
        Hostile{"ScriptedRedesignsCountInTheBudget",
                kGood + "events:\n" + [] {
                  std::string e;
                  for (int i = 0; i < 3; ++i) e += "  - {t: 0." + std::to_string(i + 1) + ", set: {drone: d0, field: type, value: lqr}}\n";
                  return e;
                }(),
                "--max-work 20000", "--max-work"},
        Hostile{"GuiMaxFramesMinusOne", "", "", "--max-frames: must be a positive number of frames", {}, "gui {scene} --max-frames -1"},
        Hostile{"ModelMotorTauInSeconds", kUsesModel, "", "motor_tau: more than 2 s", seed_quad_with("motor_tau: 0.02 ", "motor_tau: 20 ")},
        Hostile{"SweepOutIsAFile", "", "", "is a file, not a folder", {}, "sweep {scene} --set world.wind.velocity=[0,0,0] --out {scene}"},
        Hostile{"GuiSpeedOutOfRange", "", "", "--speed: must be between 0.1 and 10", {}, "gui {scene} --speed 50"},
        Hostile{"GuiRenderScaleOutOfRange", "", "", "--render-scale: must be between 0.25 and 1", {}, "gui {scene} --render-scale 2"},
        Hostile{"GuiScreenshotWithoutFrames", "", "", "--screenshot: needs --max-frames", {}, "gui {scene} --screenshot {dir}/s.png"},
        Hostile{"TuneUnknownDrone", "", "", "--drone: no drone named 'nope'", {}, "tune {scene} --drone nope"},
        Hostile{"TuneBadAxis", "", "", "--axis: expected x, y or z", {}, "tune {scene} --axis w"},
        // analyze: weights and systems.
        Hostile{"AnalyzeNegativeWeight",
                "",
                "",
                "--q: state weights must be finite and not negative",
                {},
                "analyze seed_quad --q 1 1 1 1 1 1 1 1 1 1 1 -1"},
        Hostile{"AnalyzeNaNWeight", "", "", "--q: state weights must be finite", {}, "analyze seed_quad --q 1 1 1 1 1 1 1 1 1 1 1 nan"},
        Hostile{"AnalyzeZeroInputWeights", "", "", "--r: input weights must be finite and positive", {}, "analyze seed_quad --r 0 0 0 0"},
        Hostile{"AnalyzeWrongWeightCount", "", "", "--q: expected 12 state weights", {}, "analyze seed_quad --q 1 2"},
        Hostile{"AnalyzeBWithNoColumns", "A: [[0, 1], [0, 0]]\nB: [[], []]\n", "", "B: rows must be non-empty", {}, kAnalyze},
        Hostile{"AnalyzeFourHundredStates", big_system(400), "", "A: at most 40 rows", {}, kAnalyze},
        Hostile{"AnalyzeNotSquare", "A: [[0, 1]]\n", "", "A: must be square", {}, kAnalyze},
        Hostile{"AnalyzeRaggedRows", "A: [[1, 2], [3]]\n", "", "A: rows must all have 2 entries", {}, kAnalyze},
        Hostile{"AnalyzeQWithoutR", "A: [[0, 1], [0, 0]]\nB: [[0], [1]]\nQ: [1, 1]\n", "", "R: Q and R come together", {}, kAnalyze},
        Hostile{"AnalyzeIndefiniteR", replaced(kSystem, "R: [1]", "R: [-1]"), "", "R: must be symmetric positive definite", {}, kAnalyze}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(Cli, InterruptWritesCompleteFilesAndExits128PlusTheSignal) {
  for (const auto& [sig, code] : {std::pair<const char*, int>{"INT", 130}, std::pair<const char*, int>{"TERM", 143}}) {
    dronesim::test::TempDir dir("interrupt");
    // GIVEN a run that would take about half a minute
    const std::string cmd = "sh -c '" + std::string(DRONESIM_BINARY) + " run " + dronesim::test::source_path("scenes/default.yaml") +
                            " --duration 10000 --out " + dir.str() + "/o >/dev/null 2>" + dir.str() + "/err.txt & pid=$!; sleep 1; kill -" +
                            sig + " $pid; wait $pid; exit $?'";
    // WHEN it gets the signal after 1 s
    const int rc = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    // THEN it exits 128 + signal, with whole files up to then and no temporary left
    EXPECT_EQ(WEXITSTATUS(rc), code) << sig;
    const auto j = nlohmann::json::parse(dronesim::test::read_file(dir.str() + "/o/summary.json"));
    EXPECT_TRUE(j["interrupted"].get<bool>());
    const double t = j["sim_time_s"].get<double>();
    EXPECT_GT(t, 1.0);
    EXPECT_LT(t, 10000.0);
    const std::string csv = dronesim::test::read_file(dir.str() + "/o/telemetry.csv");
    EXPECT_EQ(csv.back(), '\n');
    for (const auto& entry : std::filesystem::directory_iterator(dir.str() + "/o")) {
      EXPECT_NE(entry.path().extension(), ".tmp") << "left behind: " << entry.path();
    }
    EXPECT_NE(dronesim::test::read_file(dir.str() + "/err.txt").find("interrupted at t ="), std::string::npos);
  }
}

TEST(Cli, AnalyzeWeightsAreCheckedLikeFlags) {
  dronesim::test::TempDir dir("analyze_weights");
  for (const std::string& args :
       {std::string("--q -1 1 1 1 1 1 1 1 1 1 1 1"), std::string("--q nan 1 1 1 1 1 1 1 1 1 1 1"), std::string("--r 0 0 0 0")}) {
    const Result r = run_cli("analyze seed_quad " + args, dir.str());
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("command-line:1:", 0), 0u) << r.err;
  }
}

TEST(Cli, ManyRefusedScriptedInputsPrintAFewLinesAndACount) {
  dronesim::test::TempDir dir("refusals");
  std::string scene = "name: refusals\nduration: 0.5\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1]}\nevents:\n";
  for (int i = 0; i < 40; ++i) scene += "  - {t: " + std::to_string(0.01 * i) + ", click: [5000, 5000]}\n";
  const Result r = run_cli("run " + dir.write("s.yaml", scene) + " --out " + dir.str() + "/o", dir.str());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 6) << r.err;  // five refusals and the count
  EXPECT_NE(r.err.find("scripted click refused: click outside the view"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dronesim: 35 more scripted inputs refused (the first 5 are shown above)"), std::string::npos) << r.err;
}

TEST(Cli, SummaryAndTelemetryAreWrittenBothOrNeither) {
  // GIVEN an output folder where summary.json cannot be written (a directory is in its way)
  dronesim::test::TempDir dir("both_or_neither");
  std::filesystem::create_directories(dir.str() + "/o/summary.json.tmp");
  const Result r =
      run_cli("run " + dronesim::test::source_path("scenes/default.yaml") + " --duration 0.5 --out " + dir.str() + "/o", dir.str());
  // THEN the run fails at run time, and no telemetry.csv is left looking complete
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/o/telemetry.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/o/telemetry.csv.tmp"));
  // AND a folder where summary.json itself goes is found before the run: one line, nothing written
  std::filesystem::create_directories(dir.str() + "/p/summary.json");
  const Result p =
      run_cli("run " + dronesim::test::source_path("scenes/default.yaml") + " --duration 0.5 --out " + dir.str() + "/p", dir.str());
  EXPECT_EQ(p.status, 1) << p.err;
  EXPECT_NE(p.err.find("--out " + dir.str() + "/p: summary.json is a folder, in the way of the file"), std::string::npos) << p.err;
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/p/telemetry.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/p/telemetry.csv.tmp"));
}

TEST(Cli, EveryDroneCrashingAtOnceStillGivesCompleteFiles) {
  dronesim::test::TempDir dir("all_crash");
  // Three drones dropped upside down with their rotors at full speed, no control.
  std::string scene = "name: all_crash\nduration: 3\ndrones:\n";
  for (int i = 0; i < 3; ++i) {
    scene += "  - {name: d" + std::to_string(i) + ", model: seed_quad, position: [" + std::to_string(2 * i) +
             ", 0, 2], rpy: [3.14159, 0, 0], rotor_speed: 800, controller: {type: open_loop}}\n";
  }
  const std::string path = dir.write("s.yaml", scene);
  const Result r = run_cli("run " + path + " --out " + dir.str() + "/o", dir.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(dronesim::test::read_file(dir.str() + "/o/summary.json"));
  ASSERT_EQ(j["drones"].size(), 3u);
  for (const auto& d : j["drones"]) {
    EXPECT_TRUE(d["crashed"].get<bool>()) << d.dump();
    EXPECT_GT(d["crash_time_s"].get<double>(), 0.0);
    EXPECT_LT(d["crash_time_s"].get<double>(), 3.0);
  }
  EXPECT_NEAR(j["sim_time_s"].get<double>(), 3.0, 1e-9);  // the run went on to its end
  // Telemetry: a header and every logged row (3 s at 100 Hz plus the first, three drones).
  const std::string csv = dronesim::test::read_file(dir.str() + "/o/telemetry.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 301);
}

TEST(Cli, RunDrawsPlotsUnlessToldNotToAndSaysWhenItCannot) {
  dronesim::test::TempDir dir("cli_plots");
  const std::string scene = dronesim::test::source_path("scenes/default.yaml");
  const std::string out = dir.str() + "/out";
  Result r = run_cli("run " + scene + " --duration 1 --out " + out, dir.str());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = dronesim::test::read_file(out + "/plots.png");
  EXPECT_GT(png.size(), 10000u);
  EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  EXPECT_FALSE(std::filesystem::exists(out + "/plots.png.tmp"));
  // --no-plots: none, and the earlier run's is gone (the folder describes this run).
  r = run_cli("run " + scene + " --duration 1 --no-plots --out " + out, dir.str());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/plots.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/summary.json"));
  // No gnuplot on PATH: the run still succeeds, and says why there is no plot.
  const std::string cmd = "env PATH=/nonexistent " + std::string(DRONESIM_BINARY) + " run " + scene + " --duration 1 --out " + out +
                          " >/dev/null 2>" + dir.str() + "/err.txt";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 0);
  EXPECT_NE(dronesim::test::read_file(dir.str() + "/err.txt").find("plots.png not drawn: gnuplot is not installed"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(out + "/plots.png"));
}

TEST(Cli, AnalyzeReadsAUrdfModel) {
  dronesim::test::TempDir dir("cli_urdf");
  const int rc = std::system((std::string(DRONESIM_BINARY) + " analyze cf2x --json > " + dir.str() + "/a.json").c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  const auto j = nlohmann::json::parse(dronesim::test::read_file(dir.str() + "/a.json"));
  EXPECT_EQ(j["model"], "cf2x");
  // sqrt(m g / (4 kf)) in rpm for gym-pybullet-drones' cf2x: 14 475.8 rpm.
  EXPECT_NEAR(j["hover"]["rotor_speed_rpm"].get<double>(), std::sqrt(0.027 * 9.81 / (4 * 3.16e-10)), 1e-6);
  const Result by_path = run_cli("analyze " + dronesim::test::source_path("assets/drones/cf2x.urdf"), dir.str());
  EXPECT_EQ(by_path.status, 0) << by_path.err;
}

TEST(Cli, RunSaysWhatTheWorldRefusedOnTheWay) {
  // A scripted LQR redesign with no solution keeps the old controller: said on stderr, not silent.
  dronesim::test::TempDir dir("cli_notes");
  const std::string scene = dir.write("kept.yaml",
                                      "name: kept\nduration: 1\ndrones:\n  - {name: d0, model: seed_quad, position: [0, 0, 1], "
                                      "controller: {type: lqr}}\nevents:\n  - {t: 0.5, set: {drone: d0, field: lqr.q, value: "
                                      "[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]}}\n");
  const Result r = run_cli("run " + scene + " --out " + dir.str() + "/out", dir.str());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("dronesim: d0: controller kept: LQR: no stabilizing Riccati solution"), std::string::npos) << r.err;
}
