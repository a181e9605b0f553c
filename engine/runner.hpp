// Headless run of a scene: a loop over one Session (engine/session.hpp) until the duration,
// with a progress bar; the Session logs telemetry, takes frames and summarises each drone.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "engine/session.hpp"

namespace dronesim {

struct RunOptions {
  std::optional<double> duration;     ///< overrides the scene's, s
  std::optional<std::uint64_t> seed;  ///< overrides the scene's
  std::string out_dir;                ///< where telemetry.csv and summary.json go ("" = none)
  bool progress = false;              ///< progress bar on stderr
  bool plots = true;                  ///< with out_dir: plots.png (--no-plots turns it off)
  FrameSink* frames = nullptr;        ///< rendered frames, if any
  double fps = 30.0;                  ///< frame rate for `frames`, Hz
  /// Called once the session exists, before the first tick: attach scripted input, replays, overlays.
  std::function<void(Session&)> on_start;
  std::optional<long> end_tick;  ///< stop at this session tick instead (replays)
  /// Polled at every tick boundary: when it turns true the run stops there and writes complete
  /// files up to that time, with "interrupted": true in summary.json (SIGINT, SIGTERM).
  std::function<bool()> interrupted;
  /// Called once the run's files are complete, before the world is torn down.
  std::function<void()> files_written;
};

/// What a run may cost before it starts. A run over any limit is refused with the figures
/// (InputError at the scene's `drones` key); each limit has a flag that raises it.
struct RunBudget {
  double max_work = 1e10;                   ///< drone-ticks (--max-work); ~1.5 h on one 2 GHz core
  double max_memory = 4.0 * (1ull << 30);   ///< bytes of resident memory (--max-memory)
  double max_output = 10.0 * (1ull << 30);  ///< bytes of telemetry.csv (--max-output)
};

/// The estimate the budget is checked against.
struct RunCost {
  double work = 0.0;    ///< drone-ticks
  double memory = 0.0;  ///< bytes, resident
  double output = 0.0;  ///< bytes of telemetry (0 without an output folder)
};

/// ticks physics ticks of the scene's drones, writing telemetry or not. The per-drone and
/// per-row figures were measured (docs/reliability.md) and rounded up.
RunCost estimate_cost(const Scene& scene, double ticks, bool telemetry);
/// Throws InputError when the cost is over the budget, naming the flag that raises the limit.
void check_budget(const Scene& scene, const RunCost& cost, const RunBudget& budget);

/// Runs the scene; with options.out_dir set writes DIR/telemetry.csv and DIR/summary.json,
/// each complete or not at all. Throws std::runtime_error on I/O failure. A run that a scripted
/// input pauses, with nothing scripted left to resume it, ends there (a note on stderr).
RunSummary run_scene(const Scene& scene, const RunOptions& options);

}  // namespace dronesim
