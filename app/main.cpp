// dronesim command line: run | gui | analyze | tune | sweep.
// Exit status: 0 done; 2 bad input (one line "FILE:LINE:COL: FIELD: what is wrong"); 1 run-time failure.
#include <unistd.h>

#include <csignal>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <new>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "app/cli.hpp"
#include "app/sweep.hpp"
#include "config/yaml_map.hpp"
#include "engine/analyze.hpp"
#include "gui/interaction.hpp"
#include "gui/overlay.hpp"
#include "gui/window.hpp"
#include "render/capture.hpp"
#include "render/onboard.hpp"
#include "engine/runner.hpp"
#include "engine/ziegler_nichols.hpp"
#include "engine/scene.hpp"

namespace {

volatile std::sig_atomic_t g_signal = 0;  ///< the signal that asked the run to stop

/// SIGINT and SIGTERM only record themselves in g_signal; `run` and `gui` stop at the next tick.
void install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = [](int sig) { g_signal = sig; };
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int run_command(const dronesim::cli::Invocation& inv) {
  const dronesim::cli::RunArgs& args = inv.run;
  dronesim::RenderOptions render;
  render.width = args.width;
  render.height = args.height;
  const dronesim::Scene scene = dronesim::load_scene(args.scene);
  if (args.fps > scene.world.physics_hz) {
    inv.fail("--fps", "must not exceed the scene's physics rate (" + dronesim::ctrl::format_number(scene.world.physics_hz) +
                          " Hz): a frame is taken at a tick");
  }
  const double duration = args.duration.value_or(scene.duration);
  if (args.duration && duration * scene.world.physics_hz > dronesim::kMaxTicks) {
    inv.fail("--duration", "longer than the limit of 1e12 physics ticks");
  }
  dronesim::check_budget(scene, dronesim::estimate_cost(scene, std::round(duration * scene.world.physics_hz), true), args.budget);
  dronesim::RunOptions opt;
  opt.duration = args.duration;
  opt.seed = args.seed;
  opt.out_dir = args.out_dir.empty() ? "out/" + scene.name : args.out_dir;
  opt.plots = !args.no_plots;
  opt.progress = isatty(STDERR_FILENO) != 0;
  long end_tick = -1;
  std::vector<dronesim::InputEvent> recorded;
  if (!args.replay.empty()) {
    recorded = dronesim::read_recording(args.replay, end_tick, scene.name);
    if (!args.duration) {
      // The replay runs to its end tick: the budget is checked against that.
      dronesim::check_budget(scene, dronesim::estimate_cost(scene, static_cast<double>(end_tick), true), args.budget);
      opt.end_tick = end_tick;
    }
  }
  // Scripted input and replays go through the interaction layer, in the pixel space of the
  // scene's camera at --size, with or without frames.
  std::unique_ptr<dronesim::Interaction> interaction;
  std::unique_ptr<dronesim::FrameCapture> capture;
  std::unique_ptr<dronesim::PanelOverlay> overlay;
  if (!args.frames_dir.empty() || !args.video.empty()) {
    capture = std::make_unique<dronesim::FrameCapture>(scene, render, args.frames_dir, args.video, args.fps);
    opt.frames = capture.get();
    opt.fps = args.fps;
  }
  // Onboard cameras share the frames' GL context when there is one.
  std::unique_ptr<dronesim::OnboardCameras> cameras;
  if (dronesim::OnboardCameras::needed(scene)) {
    cameras = std::make_unique<dronesim::OnboardCameras>(scene, dronesim::OnboardCameras::Options{opt.out_dir, args.sensors}, !capture);
  }
  opt.on_start = [&](dronesim::Session& session) {
    if (cameras) session.add_observer(cameras.get());
    if (scene.inputs.empty() && recorded.empty() && !args.gui_overlay) return;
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
    if (args.gui_overlay) {
      overlay = std::make_unique<dronesim::PanelOverlay>(*interaction);
      capture->set_overlay([&](int w, int h) { overlay->draw(w, h, 1.0 / args.fps); });
    }
  };
  // SIGINT / SIGTERM: stop at the next tick, write complete files, exit 128 + signal.
  install_stop_signals();
  opt.interrupted = [] { return g_signal != 0; };
  // Once the files are in place, a signal ends the process at once: the world's teardown and
  // the frees need not be waited for.
  opt.files_written = [] {
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
  };
  const dronesim::RunSummary s = dronesim::run_scene(scene, opt);
  int crashed = 0;
  for (const auto& d : s.drones) crashed += d.crashed ? 1 : 0;
  std::printf("%s: %.3f s simulated in %.3f s (%.1fx real time), %zu drones, %d crashed -> %s/\n", s.scene.c_str(), s.sim_time_s,
              s.wall_time_s, s.real_time_factor, s.drones.size(), crashed, opt.out_dir.c_str());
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
  if (what.find('/') != std::string::npos || what.ends_with(".yaml") || what.ends_with(".urdf")) return what;
  const std::string model = dronesim::find_model_file(what, "./scene.yaml");
  return model.empty() ? what : model;
}

int analyze_command(const dronesim::cli::AnalyzeArgs& args) {
  dronesim::AnalyzeOptions opt;
  if (!args.q.empty()) opt.q = Eigen::Map<const Eigen::VectorXd>(args.q.data(), 12);
  if (!args.r.empty()) opt.r = Eigen::Map<const Eigen::VectorXd>(args.r.data(), 4);
  const nlohmann::json report = dronesim::analyze_file(resolve_analysis_input(args.input), opt);
  std::fputs(args.json ? (report.dump(2) + "\n").c_str() : dronesim::format_analysis(report).c_str(), stdout);
  return 0;
}

int tune_command(const dronesim::cli::Invocation& inv) {
  const dronesim::cli::TuneArgs& args = inv.tune;
  const dronesim::Scene scene = dronesim::load_scene(args.scene);
  const int index = args.drone.empty() ? 0 : scene.drone_index(args.drone);
  if (index < 0) inv.fail("--drone", "no drone named '" + args.drone + "' in " + args.scene);
  dronesim::RunCost cost;
  cost.work = dronesim::ziegler_nichols_max_ticks(scene);  // one drone
  dronesim::check_budget(scene, cost, args.budget);
  const bool as_json = args.json;
  const std::string& axis_name = args.axis_name;
  const int axis = args.axis;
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
    std::printf("%s, axis %s: no sustained oscillation for K_p up to %g: no ultimate gain\n", scene.drones[index].name.c_str(),
                axis_name.c_str(), r.trials.back().kp);
  } else {
    std::printf("%s, axis %s: K_u = %.4g N/m, T_u = %.4g s (%zu simulations)\n", scene.drones[index].name.c_str(), axis_name.c_str(), r.ku,
                r.tu, r.trials.size());
    std::printf("Ziegler-Nichols: K_p = 0.6 K_u = %.4g, K_i = 1.2 K_u / T_u = %.4g, K_d = 0.075 K_u T_u = %.4g\n", r.gains.kp, r.gains.ki,
                r.gains.kd);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const dronesim::cli::Invocation inv = dronesim::cli::parse(argc, argv);
    using Command = dronesim::cli::Invocation::Command;
    switch (inv.command) {
      case Command::help:
        std::fputs(inv.help.c_str(), stdout);
        return 0;
      case Command::gui: {
        dronesim::GuiOptions o = inv.gui.window;
        const std::string file = inv.gui.scene.empty() ? std::string(DRONESIM_SOURCE_ROOT) + "/scenes/click_demo.yaml" : inv.gui.scene;
        const dronesim::Scene scene = dronesim::load_scene(file);
        dronesim::check_budget(scene, dronesim::estimate_cost(scene, 0.0, false), dronesim::RunBudget{});
        // SIGINT / SIGTERM as for `run`: the window closes at the next frame, the files are
        // completed up to that tick, exit 128 + signal.
        install_stop_signals();
        o.interrupted = [] { return g_signal != 0; };
        const int rc = dronesim::run_window(scene, o);
        if (g_signal != 0) {
          std::fprintf(stderr, "dronesim: interrupted; the files hold the run up to then\n");
          return 128 + g_signal;
        }
        return rc;
      }
      case Command::run:
        return run_command(inv);
      case Command::tune:
        return tune_command(inv);
      case Command::analyze:
        return analyze_command(inv.analyze);
      case Command::sweep: {
        const dronesim::cli::SweepArgs& a = inv.sweep;
        const dronesim::sweep::FlagColumns columns{inv.column("sweep"), inv.column("--out"), inv.column("--resume"), inv.column("--metric"),
                                                   inv.column("--gather")};
        if (!a.gather.empty()) return dronesim::sweep::gather(a.gather, a.metric, false, columns);
        dronesim::sweep::Options o;
        o.columns = columns;
        o.scene = a.scene;
        for (std::size_t i = 0; i < a.sets.size(); ++i) o.sets.push_back({a.sets[i], a.set_columns[i]});
        o.seeds = a.seeds;
        o.out_dir = a.out_dir;
        o.jobs = a.jobs;
        o.hosts = a.hosts;
        o.emit = a.emit;
        o.resume = a.resume;
        if (!a.metric.empty()) o.metric = a.metric;
        return dronesim::sweep::run(o);
      }
    }
  } catch (const dronesim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    // The budget checks (--budget) should stop a scene this large before it starts; if one gets
    // through, the user still gets our line, not the library's name for it.
    std::fprintf(
        stderr,
        "dronesim: error: out of memory: the scene asks for more than this machine has (the run budget: --max-memory, --max-work)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dronesim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
