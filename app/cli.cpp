#include "app/cli.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>

#include "config/yaml_map.hpp"

namespace dronesim::cli {
namespace {

/// Column of `flag` on the command line: the argument's index (1 when it is not there).
int column_of(const std::vector<std::string>& argv, const std::string& flag) {
  int pos = 1;
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] == flag || argv[i].rfind(flag + "=", 0) == 0) pos = static_cast<int>(i);
  }
  return pos;
}

/// "WxH" within [lo, 8192] on both sides.
void parse_size(const Invocation& inv, const std::string& text, int& w, int& h, int lo) {
  // from_chars, not sscanf: an overflowing number is an error, not a wrapped one.
  const char* end = text.data() + text.size();
  const auto [x_end, ec1] = std::from_chars(text.data(), end, w);
  const bool sep = ec1 == std::errc() && x_end != end && *x_end == 'x';
  const auto [h_end, ec2] = sep ? std::from_chars(x_end + 1, end, h) : std::from_chars_result{x_end, std::errc::invalid_argument};
  if (!sep || ec2 != std::errc() || h_end != end || w < lo || h < lo || w > 8192 || h > 8192) {
    inv.fail("--size", "expected WxH between " + std::to_string(lo) + "x" + std::to_string(lo) + " and 8192x8192, e.g. 640x480");
  }
}

/// A seed: a whole number from 0 to 2^53, as in scene files.
std::optional<std::uint64_t> parse_seed(const Invocation& inv, const std::optional<std::string>& text) {
  if (!text) return std::nullopt;
  std::uint64_t v = 0;
  const char* end = text->data() + text->size();
  const auto [ptr, ec] = std::from_chars(text->data(), end, v);
  if (text->empty() || ec != std::errc() || ptr != end || v > (1ULL << 53)) {
    inv.fail("--seed", "must be a whole number from 0 to 2^53");
  }
  return v;
}

void check_limit(const Invocation& inv, const std::optional<double>& v, const char* flag, double& into) {
  if (!v) return;
  if (!(std::isfinite(*v) && *v > 0.0)) inv.fail(flag, "must be a positive number");
  into = *v;
}

/// The option of `app` (or its subcommands) that a CLI11 message is about: the longest name
/// that occurs in it; "arguments" when none does.
std::string flag_in_message(const CLI::App& app, const std::string& message) {
  std::string best;
  const auto consider = [&](const std::string& name) {
    if (!name.empty() && name.size() > best.size() && message.find(name) != std::string::npos) best = name;
  };
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    for (const CLI::Option* opt : sub->get_options()) {
      for (const std::string& l : opt->get_lnames()) consider("--" + l);
      if (opt->get_positional()) consider(opt->get_name());
    }
  }
  return best.empty() ? "arguments" : best;
}

}  // namespace

void Invocation::fail(const std::string& flag, const std::string& what) const {
  throw InputError("command-line", 1, column_of(argv, flag), flag, what);
}

int Invocation::column(const std::string& flag) const { return column_of(argv, flag); }

namespace {

/// What the options are read into before they are checked: text, and values that may be unset.
struct Raw {
  std::optional<std::string> run_seed, run_out, gui_seed, seeds_text;
  std::optional<double> max_work, max_memory, max_output, tune_max_work, render_scale;
  std::optional<long> max_frames;  ///< as given (the window's -1, "no limit", is not a value to give)
  std::string run_size = "640x480", gui_size;
};

struct Commands {
  CLI::App *run = nullptr, *gui = nullptr, *analyze = nullptr, *tune = nullptr, *sweep = nullptr;
};

/// The commands and their options (CLI11), bound to the invocation's fields or to `raw`.
Commands declare(CLI::App& app, Invocation& inv, Raw& raw) {
  Commands c;
  RunArgs& r = inv.run;
  CLI::App* run = c.run = app.add_subcommand("run", "run a scene headless; write telemetry.csv and summary.json");
  run->add_option("scene", r.scene, "scene file (YAML)")->required();
  run->add_option("--duration", r.duration, "simulated seconds (default: the scene's)");
  run->add_option("--out", raw.run_out, "output directory (default: out/<scene name>)");
  run->add_option("--seed", raw.run_seed, "random seed (default: the scene's)");
  run->add_option("--frames", r.frames_dir, "write numbered PNG frames into this directory");
  run->add_option("--fps", r.fps, "frames per second of simulated time (default 30)");
  run->add_option("--size", raw.run_size, "frame size WxH (default 640x480)");
  run->add_option("--video", r.video, "write an MP4 video through ffmpeg");
  run->add_option("--replay", r.replay, "replay the input recorded by `dronesim gui --record FILE`");
  run->add_flag("--gui-overlay", r.gui_overlay, "draw the GUI panel into the frames");
  run->add_flag("--no-plots", r.no_plots, "do not draw DIR/plots.png (position against reference, attitude error, thrust, rotor speeds)");
  run->add_flag("--sensors", r.sensors, "save every onboard camera's images into DIR/cameras (not only those with save: true)");
  run->add_option("--max-work", raw.max_work, "refuse runs over this many drone-ticks (default 1e10)");
  run->add_option("--max-memory", raw.max_memory, "refuse runs needing more bytes of memory (default 4 GiB)");
  run->add_option("--max-output", raw.max_output, "refuse runs writing more bytes of telemetry (default 10 GiB)");

  GuiOptions& g = inv.gui.window;
  raw.gui_size = std::to_string(g.width) + "x" + std::to_string(g.height);
  CLI::App* gui = c.gui = app.add_subcommand("gui", "open the interactive window (default scene: scenes/click_demo.yaml)");
  gui->add_option("scene", inv.gui.scene, "scene file (YAML)");
  gui->add_option("--size", raw.gui_size, "window size WxH (default " + raw.gui_size + ")");
  gui->add_option("--max-frames", raw.max_frames, "draw this many frames, then exit 0");
  gui->add_option("--screenshot", g.screenshot, "save the window as PNG after the last frame (with --max-frames)");
  gui->add_option("--record", g.record, "write the input events with their ticks (for run --replay)");
  gui->add_option("--out", g.out_dir, "also write telemetry.csv and summary.json here");
  gui->add_option("--seed", raw.gui_seed, "random seed (default: the scene's)");
  gui->add_option("--speed", g.speed, "real-time factor to start with, 0.1 to 10 (default 1)");
  gui->add_option("--render-scale", raw.render_scale,
                  "draw the 3D view at this fraction of the window's resolution, 0.25 to 1 (default: automatic on software GL)");

  AnalyzeArgs& a = inv.analyze;
  CLI::App* analyze = c.analyze = app.add_subcommand("analyze", "hover linearisation, eigenvalues, LQR and cascaded poles");
  analyze->add_option("input", a.input, "model name (seed_quad), model file, or linear-system file")->required();
  analyze->add_option("--q", a.q, "LQR state weights (12), overriding the model's");
  analyze->add_option("--r", a.r, "LQR input weights (4), overriding the model's");
  analyze->add_flag("--json", a.json, "machine-readable output");

  TuneArgs& t = inv.tune;
  CLI::App* tune = c.tune = app.add_subcommand("tune", "Ziegler-Nichols tuning of one axis of a drone, in simulation");
  tune->add_option("scene", t.scene, "scene file with the drone")->required();
  tune->add_option("--drone", t.drone, "drone name (default: the first)");
  tune->add_option("--axis", t.axis_name, "x, y or z (default z)");
  tune->add_flag("--json", t.json, "machine-readable output");
  tune->add_option("--max-work", raw.tune_max_work, "refuse tuning over this many drone-ticks (default 1e10)");

  SweepArgs& sw = inv.sweep;
  CLI::App* sweep = c.sweep =
      app.add_subcommand("sweep", "run a scene over the Cartesian product of --set values and --seeds (GNU parallel or Slurm)");
  sweep->add_option("scene", sw.scene, "scene file (YAML)");
  sweep->add_option("--set", sw.sets, "KEY=VALUES: sweep KEY over a YAML list, e.g. drones[cf].controller.gains.kp=[[4,4,6],[6,6,8]]")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sweep->add_option("--seeds", raw.seeds_text, "A..B: every seed from A to B (inclusive)");
  sweep->add_option("--out", sw.out_dir, "the sweep's folder (variants/, jobs.txt, runs/, sweep.csv, sweep.png)");
  sweep->add_option("--jobs", sw.jobs, "runs at once (default: one per core; Slurm: the array's %M, default 64)");
  sweep->add_option("--hosts", sw.hosts, "GNU parallel --sshloginfile: spread the runs over these ssh hosts");
  sweep->add_option("--emit", sw.emit, "slurm: write sweep.sbatch and stop; jobs: write jobs.txt and stop");
  sweep->add_flag("--resume", sw.resume, "finish a stopped sweep in --out: run only what is missing or failed");
  sweep->add_option("--gather", sw.gather, "build sweep.csv and sweep.png of the sweep in this folder, and stop");
  sweep->add_option("--metric", sw.metric, "what sweep.png plots (default final_error_m, the worst drone; or DRONE.METRIC, swarm.METRIC)");
  return c;
}

/// Parses; CLI11's errors become one InputError naming the option at its column. False when help
/// was asked for (inv.help holds it).
bool parse_or_explain(CLI::App& app, Invocation& inv, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    inv.command = Invocation::Command::help;
    const CLI::App* sub = nullptr;
    for (const CLI::App* s : app.get_subcommands()) sub = s;
    inv.help = sub ? sub->help() : app.help();
    return false;
  } catch (const CLI::ExtrasError& e) {
    // Unknown flags or one argument too many: name the first such argument.
    const std::vector<std::string> extras = app.remaining(true);
    std::string first = extras.empty() ? std::string("arguments") : extras.front();
    for (const std::string& x : extras) {
      if (x.rfind('-', 0) == 0) {
        first = x;
        break;
      }
    }
    throw InputError("command-line", 1, column_of(inv.argv, first), first,
                     first.rfind('-', 0) == 0 ? "unknown option (see --help)" : "unexpected argument (see --help)");
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      throw InputError("command-line", 1, 1, argv[1], "unknown command (expected run, gui, analyze, tune or sweep)");
    }
    // CLI11's message names the option; the error names it too, at its position.
    const std::string flag = flag_in_message(app, e.what());
    std::string what = e.what();
    if (what.rfind(flag + ": ", 0) == 0) what.erase(0, flag.size() + 2);  // "--fps: --fps: ..." once
    throw InputError("command-line", 1, column_of(inv.argv, flag), flag, what);
  }
  return true;
}

/// `run`: durations, sizes, frames and the run budget.
void check_run(Invocation& inv, const Raw& raw) {
  RunArgs& r = inv.run;
  inv.command = Invocation::Command::run;
  if (r.duration && !(std::isfinite(*r.duration) && *r.duration > 0.0)) {
    inv.fail("--duration", "must be a positive number of seconds");
  }
  if (raw.run_out && raw.run_out->empty()) inv.fail("--out", "must not be empty (leave it out for out/<scene name>)");
  r.out_dir = raw.run_out.value_or("");
  r.seed = parse_seed(inv, raw.run_seed);
  if (!(std::isfinite(r.fps) && r.fps > 0.0)) inv.fail("--fps", "must be a positive number of frames per second");
  parse_size(inv, raw.run_size, r.width, r.height, 16);
  if (r.gui_overlay && r.frames_dir.empty() && r.video.empty()) {
    inv.fail("--gui-overlay", "draws the panel into frames: give --frames DIR or --video FILE too");
  }
  if (!r.video.empty() && !r.video.ends_with(".mp4")) inv.fail("--video", "expected a file name ending in .mp4");
  check_limit(inv, raw.max_work, "--max-work", r.budget.max_work);
  check_limit(inv, raw.max_memory, "--max-memory", r.budget.max_memory);
  check_limit(inv, raw.max_output, "--max-output", r.budget.max_output);
}

/// `gui`: the window's size, frames, speed and render scale.
void check_gui(Invocation& inv, const Raw& raw) {
  GuiOptions& g = inv.gui.window;
  inv.command = Invocation::Command::gui;
  parse_size(inv, raw.gui_size, g.width, g.height, 480);
  if (raw.max_frames) {
    if (*raw.max_frames <= 0) inv.fail("--max-frames", "must be a positive number of frames");
    g.max_frames = *raw.max_frames;
  }
  if (!g.screenshot.empty() && g.max_frames < 0) inv.fail("--screenshot", "needs --max-frames N");
  if (!(g.speed >= 0.1 && g.speed <= 10.0)) inv.fail("--speed", "must be between 0.1 and 10");
  if (raw.render_scale) {
    if (!(*raw.render_scale >= 0.25 && *raw.render_scale <= 1.0)) inv.fail("--render-scale", "must be between 0.25 and 1");
    g.render_scale = *raw.render_scale;
  }
  g.seed = parse_seed(inv, raw.gui_seed);
}

/// `analyze`: the LQR weights.
void check_analyze(Invocation& inv, const Raw&) {
  AnalyzeArgs& a = inv.analyze;
  inv.command = Invocation::Command::analyze;
  if (!a.q.empty() && a.q.size() != 12) inv.fail("--q", "expected 12 state weights");
  for (double v : a.q) {
    if (!(std::isfinite(v) && v >= 0.0)) inv.fail("--q", "state weights must be finite and not negative");
  }
  if (!a.r.empty() && a.r.size() != 4) inv.fail("--r", "expected 4 input weights");
  for (double v : a.r) {
    if (!(std::isfinite(v) && v > 0.0)) inv.fail("--r", "input weights must be finite and positive");
  }
}

/// `tune`: the axis and the budget.
void check_tune(Invocation& inv, const Raw& raw) {
  TuneArgs& t = inv.tune;
  inv.command = Invocation::Command::tune;
  const std::string axes = "xyz";
  if (t.axis_name.size() != 1 || axes.find(t.axis_name) == std::string::npos) inv.fail("--axis", "expected x, y or z");
  t.axis = static_cast<int>(axes.find(t.axis_name));
  check_limit(inv, raw.tune_max_work, "--max-work", t.budget.max_work);
}

/// `sweep`: what it sweeps, where, and how (a gather takes only its folder).
void check_sweep(Invocation& inv, const Raw& raw) {
  SweepArgs& sw = inv.sweep;
  inv.command = Invocation::Command::sweep;
  // The position of each --set, so that an error names the right one.
  for (std::size_t i = 1; i < inv.argv.size(); ++i) {
    if (inv.argv[i] == "--set" && i + 1 < inv.argv.size()) sw.set_columns.push_back(static_cast<int>(i + 1));
    if (inv.argv[i].rfind("--set=", 0) == 0) sw.set_columns.push_back(static_cast<int>(i));
  }
  sw.set_columns.resize(sw.sets.size(), column_of(inv.argv, "--set"));
  if (!sw.gather.empty()) {
    if (!sw.scene.empty() || !sw.sets.empty() || raw.seeds_text || !sw.out_dir.empty() || !sw.emit.empty() || sw.resume) {
      inv.fail("--gather", "takes only the sweep's folder (and --metric)");
    }
    return;
  }
  if (sw.scene.empty()) inv.fail("sweep", "expected a scene file (or --gather DIR)");
  if (sw.out_dir.empty()) inv.fail("--out", "a sweep needs its own folder: give --out DIR");
  if (sw.jobs < 0 || sw.jobs > 100000) inv.fail("--jobs", "must be a number of runs from 1 to 100000 (0: one per core)");
  if (!sw.emit.empty() && sw.emit != "slurm" && sw.emit != "jobs") inv.fail("--emit", "expected slurm or jobs");
  if (!sw.emit.empty() && !sw.hosts.empty()) inv.fail("--hosts", "is for GNU parallel; not with --emit");
  if (!sw.emit.empty() && sw.resume) inv.fail("--resume", "resumes a GNU parallel sweep; not with --emit");
  if (raw.seeds_text) {
    const std::string& text = *raw.seeds_text;
    const std::size_t dots = text.find("..");
    std::uint64_t first = 0, last = 0;
    const auto whole = [](const char* from, const char* to, std::uint64_t& v) {
      const auto [ptr, ec] = std::from_chars(from, to, v);
      return from != to && ec == std::errc() && ptr == to;
    };
    const bool ok = dots != std::string::npos && whole(text.data(), text.data() + dots, first) &&
                    whole(text.data() + dots + 2, text.data() + text.size(), last);
    if (!ok || first > last || last > (1ULL << 53)) inv.fail("--seeds", "expected A..B, whole numbers with A <= B <= 2^53, e.g. 1..20");
    if (last - first >= 100000) inv.fail("--seeds", "more than 100000 seeds");
    for (std::uint64_t s = first; s <= last; ++s) sw.seeds.push_back(s);
  }
}

}  // namespace

Invocation parse(int argc, const char* const* argv) {
  Invocation inv;
  inv.argv.assign(argv, argv + argc);
  CLI::App app{"dronesim: rigid-body quadrotors in a Bullet world, each with its own controller"};
  app.require_subcommand(1);
  Raw raw;
  const Commands c = declare(app, inv, raw);
  if (!parse_or_explain(app, inv, argc, argv)) return inv;
  if (*c.run) check_run(inv, raw);
  else if (*c.gui) check_gui(inv, raw);
  else if (*c.analyze) check_analyze(inv, raw);
  else if (*c.tune) check_tune(inv, raw);
  else if (*c.sweep) check_sweep(inv, raw);
  return inv;
}

}  // namespace dronesim::cli
