#include "engine/runner.hpp"

#include <cmath>
#include <cstdio>

#include "config/yaml_map.hpp"
#include "engine/tunable.hpp"

namespace dronesim {
namespace {

void draw_progress(double frac, double rtf) {
  const int width = 40;
  const int filled = static_cast<int>(frac * width);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1fx real time", filled, "########################################", width - filled, "",
               static_cast<int>(frac * 100.0), rtf);
  std::fflush(stderr);
}

/// Whole numbers under a million as they are, others to three figures.
std::string figure(double v) {
  char buf[32];
  if (v < 1e6 && v == std::floor(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string wall_time(double seconds) {
  if (seconds < 120.0) return figure(std::ceil(seconds)) + " s";
  if (seconds < 7200.0) return figure(std::round(seconds / 60.0)) + " min";
  return figure(std::round(seconds / 3600.0)) + " h";
}

std::string gigabytes(double bytes) { return figure(bytes / 1e9) + " GB"; }

}  // namespace

RunCost estimate_cost(const Scene& scene, double ticks, bool telemetry) {
  // Measured: ~10 kB resident per drone (Bullet body, controller, metrics) over a ~20 MB base;
  // telemetry.csv ~450 bytes per row. Rounded up to 16 kB, 32 MB and 512 bytes.
  const auto drones = static_cast<double>(scene.drones.size());
  RunCost c;
  c.work = drones * ticks;
  // A scripted change of a drone's controller may be a new LQR design (a Riccati solve, about
  // 9 ms, as much as 18,000 drone-ticks): each counts that much. 1e5 of them ran for 15 min.
  constexpr double kRedesignWork = 2e4;
  for (const InputEvent& e : scene.inputs) {
    if (e.kind != InputEvent::Kind::set) continue;
    const FieldSpec* spec = find_field(e.field);
    if (spec && spec->scope == FieldSpec::Scope::controller) c.work += kRedesignWork;
  }
  c.memory = 32e6 + 16e3 * drones;
  const double rows = drones * std::floor(ticks / std::round(scene.world.physics_hz / scene.world.log_hz) + 1.0);
  c.output = telemetry ? 512.0 * rows : 0.0;
  return c;
}

void check_budget(const Scene& scene, const RunCost& cost, const RunBudget& budget) {
  const std::string what = std::to_string(scene.drones.size()) + " drones for " +
                           figure(cost.work / std::max<double>(1.0, static_cast<double>(scene.drones.size()))) + " ticks";
  const auto refuse = [&](const std::string& why) {
    throw InputError(scene.file, scene.drones_line, scene.drones_col, "drones", what + " " + why);
  };
  if (cost.work > budget.max_work) {
    refuse("is " + figure(cost.work) + " drone-ticks (about " + wall_time(cost.work * 0.5e-6) + " at 0.5 us each), over the limit of " +
           figure(budget.max_work) + "; raise it with --max-work");
  }
  if (cost.memory > budget.max_memory) {
    refuse("needs about " + gigabytes(cost.memory) + " of memory, over the limit of " + gigabytes(budget.max_memory) +
           "; raise it with --max-memory");
  }
  if (cost.output > budget.max_output) {
    refuse("writes about " + gigabytes(cost.output) + " of telemetry, over the limit of " + gigabytes(budget.max_output) +
           "; lower world.log_hz or raise the limit with --max-output");
  }
}

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  SessionOptions so;
  so.seed = options.seed;
  so.out_dir = options.out_dir;
  so.plots = options.plots;
  Session session(scene, so);
  if (options.on_start) options.on_start(session);
  if (options.frames) session.add_frame_sink(options.frames, options.fps);

  const double duration = options.duration.value_or(scene.duration);
  const long total_ticks = options.end_tick.value_or(std::lround(duration * scene.world.physics_hz));
  const long progress_every = std::max(1L, total_ticks / 200);
  bool stopped = false;
  while (session.ticks() < total_ticks) {
    if (options.interrupted && options.interrupted()) {
      stopped = true;
      break;
    }
    if (!session.step() && session.paused() && !session.input_pending()) {
      std::fprintf(stderr, "dronesim: paused at t = %.3f s by scripted input, with nothing left to resume it: the run ends here\n",
                   session.world().time());
      break;
    }
    if (options.progress && session.ticks() % progress_every == 0) {
      draw_progress(static_cast<double>(session.ticks()) / static_cast<double>(total_ticks),
                    session.world().time() / std::max(1e-9, session.wall_seconds()));
    }
  }
  if (options.progress) std::fputc('\n', stderr);
  RunSummary summary = session.finish(stopped);
  if (options.files_written) options.files_written();
  // What the world refused or noted on the way (a controller kept, plots not drawn): said, not
  // silent, but a few lines however many there were.
  const std::vector<std::string>& notes = session.messages();
  constexpr std::size_t kShown = 5;
  for (std::size_t i = 0; i < notes.size() && i < kShown; ++i) std::fprintf(stderr, "dronesim: %s\n", notes[i].c_str());
  if (notes.size() > kShown) std::fprintf(stderr, "dronesim: ... and %zu more notes like these\n", notes.size() - kShown);
  return summary;
}

}  // namespace dronesim
