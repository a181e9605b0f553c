#include "engine/runner.hpp"

#include <cmath>
#include <cstdio>

namespace dronesim {
namespace {

void draw_progress(double frac, double rtf) {
  const int width = 40;
  const int filled = static_cast<int>(frac * width);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%%  %.1fx real time", filled, "########################################",
               width - filled, "", static_cast<int>(frac * 100.0), rtf);
  std::fflush(stderr);
}

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  SessionOptions so;
  so.seed = options.seed;
  so.out_dir = options.out_dir;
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
  return session.finish(stopped);
}

}  // namespace dronesim
