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
  std::optional<double> duration;       ///< overrides the scene's, s
  std::optional<std::uint64_t> seed;    ///< overrides the scene's
  std::string out_dir;                  ///< where telemetry.csv and summary.json go ("" = none)
  bool progress = false;                ///< progress bar on stderr
  FrameSink* frames = nullptr;          ///< rendered frames, if any
  double fps = 30.0;                    ///< frame rate for `frames`, Hz
  /// Called once the session exists, before the first tick: attach scripted input, replays, overlays.
  std::function<void(Session&)> on_start;
  std::optional<long> end_tick;         ///< stop at this session tick instead (replays)
  /// Polled at every tick boundary: when it turns true the run stops there and writes complete
  /// files up to that time, with "interrupted": true in summary.json (SIGINT, SIGTERM).
  std::function<bool()> interrupted;
};

/// Runs the scene; with options.out_dir set writes DIR/telemetry.csv and DIR/summary.json,
/// each complete or not at all. Throws std::runtime_error on I/O failure. A run that a scripted
/// input pauses, with nothing scripted left to resume it, ends there (a note on stderr).
RunSummary run_scene(const Scene& scene, const RunOptions& options);

}  // namespace dronesim
