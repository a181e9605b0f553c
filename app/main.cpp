// dronesim command line: run | gui | analyze | tune.
// Exit status: 0 done; 2 bad input (one line "FILE:LINE:COL: FIELD: what is wrong"); 1 run-time failure.
#include <unistd.h>

#include <csignal>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "drones/input_error.hpp"
#include "engine/analyze.hpp"
#include "gui/interaction.hpp"
#include "gui/overlay.hpp"
#include "gui/window.hpp"
#include "render/capture.hpp"
#include "engine/runner.hpp"
#include "engine/tuning.hpp"
#include "engine/scene.hpp"

namespace {

volatile std::sig_atomic_t g_signal = 0;  ///< the signal that asked the run to stop

/// Bad flag values are reported like file errors; the "file" is the command line and the
/// column is the argument's position in it.
[[noreturn]] void flag_error(int argc, char** argv, const std::string& flag, const std::string& what) {
  int pos = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind(flag, 0) == 0) pos = i;
  }
  throw dronesim::InputError("command-line", 1, pos, flag, what);
}

struct FrameFlags {
  std::string frames_dir;
  std::string video;
  double fps = 30.0;
  std::string size = "640x480";
  bool gui_overlay = false;
};

/// "WxH" within [lo, hi] on both sides, else a flag error.
void parse_size(const std::string& text, int& w, int& h, int lo, const char* flag, int argc, char** argv) {
  // from_chars, not sscanf: an overflowing number is an error, not a wrapped one.
  const char* end = text.data() + text.size();
  const auto [x_end, ec1] = std::from_chars(text.data(), end, w);
  const bool sep = ec1 == std::errc() && x_end != end && *x_end == 'x';
  const auto [h_end, ec2] = sep ? std::from_chars(x_end + 1, end, h) : std::from_chars_result{x_end, std::errc::invalid_argument};
  if (!sep || ec2 != std::errc() || h_end != end || w < lo || h < lo || w > 8192 || h > 8192) {
    flag_error(argc, argv, flag, "expected WxH between " + std::to_string(lo) + "x" + std::to_string(lo) +
                                     " and 8192x8192, e.g. 640x480");
  }
}

/// A seed flag: a whole number from 0 to 2^53, as in scene files.
std::optional<std::uint64_t> parse_seed(const std::optional<std::string>& text, int argc, char** argv) {
  if (!text) return std::nullopt;
  std::uint64_t v = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (text->empty() || ec != std::errc() || ptr != end || v > (1ULL << 53)) {
    flag_error(argc, argv, "--seed", "must be a whole number from 0 to 2^53");
  }
  return v;
}

int run_command(const std::string& scene_file, std::optional<double> duration, std::optional<std::uint64_t> seed,
                std::optional<std::string> out_flag, const FrameFlags& ff, const std::string& replay, int argc,
                char** argv) {
  if (duration && !(std::isfinite(*duration) && *duration > 0.0)) {
    flag_error(argc, argv, "--duration", "must be a positive number of seconds");
  }
  if (out_flag && out_flag->empty()) flag_error(argc, argv, "--out", "must not be empty (leave it out for out/<scene name>)");
  const std::string out_dir = out_flag.value_or("");
  if (!(std::isfinite(ff.fps) && ff.fps > 0.0)) flag_error(argc, argv, "--fps", "must be a positive number of frames per second");
  dronesim::RenderOptions render;
  parse_size(ff.size, render.width, render.height, 16, "--size", argc, argv);
  if (ff.gui_overlay && ff.frames_dir.empty() && ff.video.empty()) {
    flag_error(argc, argv, "--gui-overlay", "draws the panel into frames: give --frames DIR or --video FILE too");
  }
  if (!ff.video.empty() && !ff.video.ends_with(".mp4")) flag_error(argc, argv, "--video", "expected a file name ending in .mp4");
  const dronesim::Scene scene = dronesim::load_scene(scene_file);
  if (ff.fps > scene.world.physics_hz) {
    flag_error(argc, argv, "--fps", "must not exceed the scene's physics rate (" + dronesim::ctrl::format_number(scene.world.physics_hz) +
                                        " Hz): a frame is taken at a tick");
  }
  if (duration && *duration * scene.world.physics_hz > dronesim::kMaxTicks) {
    flag_error(argc, argv, "--duration", "longer than the limit of 1e12 physics ticks");
  }
  dronesim::RunOptions opt;
  opt.duration = duration;
  opt.seed = seed;
  opt.out_dir = out_dir.empty() ? "out/" + scene.name : out_dir;
  opt.progress = isatty(STDERR_FILENO) != 0;
  long end_tick = -1;
  std::vector<dronesim::InputEvent> recorded;
  if (!replay.empty()) {
    recorded = dronesim::read_recording(replay, end_tick);
    if (!duration) opt.end_tick = end_tick;
  }
  // Scripted input and replays go through the interaction layer, in the pixel space of the
  // scene's camera at --size, with or without frames.
  std::unique_ptr<dronesim::Interaction> interaction;
  std::unique_ptr<dronesim::FrameCapture> capture;
  std::unique_ptr<dronesim::PanelOverlay> overlay;
  if (!ff.frames_dir.empty() || !ff.video.empty()) {
    capture = std::make_unique<dronesim::FrameCapture>(scene, render, ff.frames_dir, ff.video, ff.fps);
    opt.frames = capture.get();
    opt.fps = ff.fps;
  }
  opt.on_start = [&](dronesim::Session& session) {
    if (scene.inputs.empty() && recorded.empty() && !ff.gui_overlay) return;
    interaction = std::make_unique<dronesim::Interaction>(session, render.width, render.height);
    interaction->add_script(scene.inputs);
    interaction->add_script(recorded);
    session.add_listener(interaction.get());
    if (!capture) return;
    // Frames show what the input did to the view and the selection.
    capture->set_view([&](dronesim::Snapshot& snap) {
      dronesim::mark_selection(snap, *interaction);
      return interaction->camera(snap);
    });
    if (ff.gui_overlay) {
      overlay = std::make_unique<dronesim::PanelOverlay>(*interaction);
      capture->set_overlay([&](int w, int h) { overlay->draw(w, h, 1.0 / ff.fps); });
    }
  };
  // SIGINT / SIGTERM: stop at the next tick, write complete files, exit 128 + signal.
  struct sigaction action {};
  action.sa_handler = [](int sig) { g_signal = sig; };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  opt.interrupted = [] { return g_signal != 0; };
  const dronesim::RunSummary s = dronesim::run_scene(scene, opt);
  int crashed = 0;
  for (const auto& d : s.drones) crashed += d.crashed ? 1 : 0;
  std::printf("%s: %.3f s simulated in %.3f s (%.1fx real time), %zu drones, %d crashed -> %s/\n", s.scene.c_str(),
              s.sim_time_s, s.wall_time_s, s.real_time_factor, s.drones.size(), crashed, opt.out_dir.c_str());
  for (const auto& d : s.drones) {
    if (d.crashed) std::printf("  %s crashed at t = %.3f s: %s\n", d.name.c_str(), d.crash_time_s, d.crash_reason.c_str());
  }
  if (s.interrupted) {
    std::fprintf(stderr, "dronesim: interrupted at t = %.3f s; the files hold the run up to then\n", s.sim_time_s);
    return 128 + g_signal;
  }
  return 0;
}

/// A model name (seed_quad) or a path to a model or system file.
std::string resolve_analysis_input(const std::string& what) {
  if (what.find('/') != std::string::npos || what.ends_with(".yaml")) return what;
  const std::string model = dronesim::find_model_file(what, "./scene.yaml");
  return model.empty() ? what : model;
}

int analyze_command(const std::string& input, const std::vector<double>& q, const std::vector<double>& r, bool as_json,
                    int argc, char** argv) {
  dronesim::AnalyzeOptions opt;
  if (!q.empty()) {
    if (q.size() != 12) flag_error(argc, argv, "--q", "expected 12 state weights");
    for (double v : q) {
      if (!(std::isfinite(v) && v >= 0.0)) flag_error(argc, argv, "--q", "state weights must be finite and not negative");
    }
    opt.q = Eigen::Map<const Eigen::VectorXd>(q.data(), 12);
  }
  if (!r.empty()) {
    if (r.size() != 4) flag_error(argc, argv, "--r", "expected 4 input weights");
    for (double v : r) {
      if (!(std::isfinite(v) && v > 0.0)) flag_error(argc, argv, "--r", "input weights must be finite and positive");
    }
    opt.r = Eigen::Map<const Eigen::VectorXd>(r.data(), 4);
  }
  const nlohmann::json report = dronesim::analyze_file(resolve_analysis_input(input), opt);
  std::fputs(as_json ? (report.dump(2) + "\n").c_str() : dronesim::format_analysis(report).c_str(), stdout);
  return 0;
}

int tune_command(const std::string& scene_file, const std::string& drone, const std::string& axis_name, bool as_json,
                 int argc, char** argv) {
  const dronesim::Scene scene = dronesim::load_scene(scene_file);
  const int index = drone.empty() ? 0 : scene.drone_index(drone);
  if (index < 0) flag_error(argc, argv, "--drone", "no drone named '" + drone + "' in " + scene_file);
  const std::string axes = "xyz";
  if (axis_name.size() != 1 || axes.find(axis_name) == std::string::npos) {
    flag_error(argc, argv, "--axis", "expected x, y or z");
  }
  const int axis = static_cast<int>(axes.find(axis_name));
  const dronesim::ZieglerNicholsResult r = dronesim::ziegler_nichols(scene, index, axis);
  if (as_json) {
    nlohmann::json j = {{"drone", scene.drones[index].name}, {"axis", axis_name}, {"found", r.found}};
    if (r.found) {
      j["ku"] = r.ku;
      j["tu"] = r.tu;
      j["gains"] = {{"kp", r.gains.kp}, {"ki", r.gains.ki}, {"kd", r.gains.kd}};
    }
    j["trials"] = nlohmann::json::array();
    for (const auto& t : r.trials) j["trials"].push_back({{"kp", t.kp}, {"growth", t.growth}, {"period", t.period}});
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!r.found) {
    std::printf("%s, axis %s: no sustained oscillation for K_p up to %g: no ultimate gain\n",
                scene.drones[index].name.c_str(), axis_name.c_str(), r.trials.back().kp);
  } else {
    std::printf("%s, axis %s: K_u = %.4g N/m, T_u = %.4g s (%zu simulations)\n", scene.drones[index].name.c_str(),
                axis_name.c_str(), r.ku, r.tu, r.trials.size());
    std::printf("Ziegler-Nichols: K_p = 0.6 K_u = %.4g, K_i = 1.2 K_u / T_u = %.4g, K_d = 0.075 K_u T_u = %.4g\n",
                r.gains.kp, r.gains.ki, r.gains.kd);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dronesim: rigid-body quadrotors in a Bullet world, each with its own controller"};
  app.require_subcommand(1);

  std::string scene_file;
  std::optional<std::string> out_dir;
  std::optional<double> duration;
  std::optional<std::string> seed;
  CLI::App* run = app.add_subcommand("run", "run a scene headless; write telemetry.csv and summary.json");
  run->add_option("scene", scene_file, "scene file (YAML)")->required();
  run->add_option("--duration", duration, "simulated seconds (default: the scene's)");
  run->add_option("--out", out_dir, "output directory (default: out/<scene name>)");
  run->add_option("--seed", seed, "random seed (default: the scene's)");
  FrameFlags frame_flags;
  run->add_option("--frames", frame_flags.frames_dir, "write numbered PNG frames into this directory");
  run->add_option("--fps", frame_flags.fps, "frames per second of simulated time (default 30)");
  run->add_option("--size", frame_flags.size, "frame size WxH (default 640x480)");
  run->add_option("--video", frame_flags.video, "write an MP4 video through ffmpeg");
  std::string replay;
  run->add_option("--replay", replay, "replay the input recorded by `dronesim gui --record FILE`");
  run->add_flag("--gui-overlay", frame_flags.gui_overlay, "draw the GUI panel into the frames");

  std::string gui_scene, gui_size = "1280x800";
  dronesim::GuiOptions gui_opt;
  std::optional<std::string> gui_seed;
  CLI::App* gui = app.add_subcommand("gui", "open the interactive window (default scene: scenes/click_demo.yaml)");
  gui->add_option("scene", gui_scene, "scene file (YAML)");
  gui->add_option("--size", gui_size, "window size WxH (default 1280x800)");
  gui->add_option("--max-frames", gui_opt.max_frames, "draw this many frames, then exit 0");
  gui->add_option("--screenshot", gui_opt.screenshot, "save the window as PNG after the last frame (with --max-frames)");
  gui->add_option("--record", gui_opt.record, "write the input events with their ticks (for run --replay)");
  gui->add_option("--out", gui_opt.out_dir, "also write telemetry.csv and summary.json here");
  gui->add_option("--seed", gui_seed, "random seed (default: the scene's)");
  gui->add_option("--speed", gui_opt.speed, "real-time factor to start with, 0.1 to 10 (default 1)");

  std::string analyze_input;
  std::vector<double> q_weights, r_weights;
  bool as_json = false;
  CLI::App* analyze = app.add_subcommand("analyze", "hover linearisation, eigenvalues, LQR and cascaded poles");
  analyze->add_option("input", analyze_input, "model name (seed_quad), model file, or linear-system file")->required();
  analyze->add_option("--q", q_weights, "LQR state weights (12), overriding the model's");
  analyze->add_option("--r", r_weights, "LQR input weights (4), overriding the model's");
  analyze->add_flag("--json", as_json, "machine-readable output");

  std::string tune_drone, tune_axis = "z";
  CLI::App* tune = app.add_subcommand("tune", "Ziegler-Nichols tuning of one axis of a drone, in simulation");
  tune->add_option("scene", scene_file, "scene file with the drone")->required();
  tune->add_option("--drone", tune_drone, "drone name (default: the first)");
  tune->add_option("--axis", tune_axis, "x, y or z (default z)");
  tune->add_flag("--json", as_json, "machine-readable output");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "command-line:1:1: arguments: %s\n", e.what());
    return 2;
  }

  try {
    if (*gui) {
      if (gui_scene.empty()) gui_scene = std::string(DRONESIM_SOURCE_ROOT) + "/scenes/click_demo.yaml";
      parse_size(gui_size, gui_opt.width, gui_opt.height, 480, "--size", argc, argv);
      if (gui_opt.max_frames == 0 || gui_opt.max_frames < -1) flag_error(argc, argv, "--max-frames", "must be a positive number of frames");
      if (!gui_opt.screenshot.empty() && gui_opt.max_frames < 0) flag_error(argc, argv, "--screenshot", "needs --max-frames N");
      if (!(gui_opt.speed >= 0.1 && gui_opt.speed <= 10.0)) flag_error(argc, argv, "--speed", "must be between 0.1 and 10");
      gui_opt.seed = parse_seed(gui_seed, argc, argv);
      const dronesim::Scene scene = dronesim::load_scene(gui_scene);
      return dronesim::run_window(scene, gui_opt);
    }
    if (*run) return run_command(scene_file, duration, parse_seed(seed, argc, argv), out_dir, frame_flags, replay, argc, argv);
    if (*tune) return tune_command(scene_file, tune_drone, tune_axis, as_json, argc, argv);
    if (*analyze) return analyze_command(analyze_input, q_weights, r_weights, as_json, argc, argv);
  } catch (const dronesim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dronesim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
