// dronesim command line: run | (analyze, gui, bench as they land).
// Exit status: 0 done; 2 bad input (one line "FILE:LINE:COL: FIELD: what is wrong"); 1 run-time failure.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "drones/input_error.hpp"
#include "engine/runner.hpp"
#include "engine/scene.hpp"

namespace {

/// Bad flag values are reported like file errors; the "file" is the command line and the
/// column is the argument's position in it.
[[noreturn]] void flag_error(int argc, char** argv, const std::string& flag, const std::string& what) {
  int pos = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]).rfind(flag, 0) == 0) pos = i;
  }
  throw dronesim::InputError("command-line", 1, pos, flag, what);
}

int run_command(const std::string& scene_file, std::optional<double> duration, std::optional<long long> seed,
                std::string out_dir, int argc, char** argv) {
  if (duration && !(std::isfinite(*duration) && *duration > 0.0)) {
    flag_error(argc, argv, "--duration", "must be a positive number of seconds");
  }
  if (seed && *seed < 0) flag_error(argc, argv, "--seed", "must not be negative");
  const dronesim::Scene scene = dronesim::load_scene(scene_file);
  dronesim::RunOptions opt;
  opt.duration = duration;
  if (seed) opt.seed = static_cast<std::uint64_t>(*seed);
  opt.out_dir = out_dir.empty() ? "out/" + scene.name : out_dir;
  opt.progress = isatty(STDERR_FILENO) != 0;
  const dronesim::RunSummary s = dronesim::run_scene(scene, opt);
  int crashed = 0;
  for (const auto& d : s.drones) crashed += d.crashed ? 1 : 0;
  std::printf("%s: %.3f s simulated in %.3f s (%.1fx real time), %zu drones, %d crashed -> %s/\n", s.scene.c_str(),
              s.sim_time_s, s.wall_time_s, s.real_time_factor, s.drones.size(), crashed, opt.out_dir.c_str());
  for (const auto& d : s.drones) {
    if (d.crashed) std::printf("  %s crashed at t = %.3f s: %s\n", d.name.c_str(), d.crash_time_s, d.crash_reason.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dronesim: rigid-body quadrotors in a Bullet world, each with its own controller"};
  app.require_subcommand(1);

  std::string scene_file, out_dir;
  std::optional<double> duration;
  std::optional<long long> seed;
  CLI::App* run = app.add_subcommand("run", "run a scene headless; write telemetry.csv and summary.json");
  run->add_option("scene", scene_file, "scene file (YAML)")->required();
  run->add_option("--duration", duration, "simulated seconds (default: the scene's)");
  run->add_option("--out", out_dir, "output directory (default: out/<scene name>)");
  run->add_option("--seed", seed, "random seed (default: the scene's)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "command-line:1:1: arguments: %s\n", e.what());
    return 2;
  }

  try {
    if (*run) return run_command(scene_file, duration, seed, out_dir, argc, argv);
  } catch (const dronesim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dronesim: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
