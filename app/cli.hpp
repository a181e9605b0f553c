// The dronesim command line, parsed and checked without running anything (so that it can be
// tested and fuzzed on its own). Every bad argument is an InputError on the "file"
// command-line, at line 1 and the column of the argument's position, naming the flag.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/runner.hpp"
#include "gui/window.hpp"

namespace dronesim::cli {

struct RunArgs {
  std::string scene;
  std::optional<double> duration;
  std::optional<std::uint64_t> seed;
  std::string out_dir;  ///< "" = out/<scene name>
  std::string frames_dir;
  std::string video;
  double fps = 30.0;
  int width = 640, height = 480;
  bool gui_overlay = false;
  bool sensors = false;  ///< --sensors: save every onboard camera's images
  bool no_plots = false;  ///< --no-plots: no DIR/plots.png
  std::string replay;
  RunBudget budget;
};

struct GuiArgs {
  std::string scene;  ///< "" = scenes/click_demo.yaml
  GuiOptions window;  ///< the window's options as run_window takes them (its defaults are the CLI's)
};

struct AnalyzeArgs {
  std::string input;
  std::vector<double> q, r;
  bool json = false;
};

struct TuneArgs {
  std::string scene, drone;
  int axis = 2;
  std::string axis_name = "z";
  bool json = false;
  RunBudget budget;
};

struct SweepArgs {
  std::string scene;
  std::vector<std::string> sets;  ///< KEY=VALUES, in order
  std::vector<int> set_columns;   ///< the position of each on the command line
  std::vector<std::uint64_t> seeds;
  std::string out_dir, hosts, emit, gather, metric;
  int jobs = 0;
  bool resume = false;
};

struct Invocation {
  enum class Command { help, run, gui, analyze, tune, sweep };
  Command command = Command::help;
  std::string help;  ///< the text to print for --help
  RunArgs run;
  GuiArgs gui;
  AnalyzeArgs analyze;
  TuneArgs tune;
  SweepArgs sweep;
  std::vector<std::string> argv;

  /// A flag error found later (e.g. against the scene): FILE is command-line, the column the
  /// flag's position.
  [[noreturn]] void fail(const std::string& flag, const std::string& what) const;
  /// Where `flag` stands on the command line (its argument index; 1 when absent).
  int column(const std::string& flag) const;
};

/// Parses and checks argv; throws InputError.
Invocation parse(int argc, const char* const* argv);

}  // namespace dronesim::cli
