#include "gui/pacing.hpp"

#include <algorithm>

namespace dronesim {

long Pacing::advance(Session& session, double wall_dt, const std::function<double()>& clock) {
  const long before = session.world().tick();
  const double start = clock();
  if (session.paused()) {
    session.step();  // applies what was asked (resume, a single step) and nothing else
    ticks_due = 0.0;
  } else if (as_fast_as_possible) {
    const double end = start + kFastBudget;
    while (clock() < end && session.step()) {}
    ticks_due = 0.0;
  } else {
    const double end = start + kRealTimeBudget;
    ticks_due += std::min(kMaxFrameSeconds, std::max(0.0, wall_dt)) * speed * session.scene().world.physics_hz;
    while (ticks_due >= 1.0 && session.step()) {
      ticks_due -= 1.0;
      if (session.ticks() % kClockEvery == 0 && clock() > end) {
        ticks_due = 0.0;  // cannot keep up: run slower than asked rather than freeze
        break;
      }
    }
    if (session.paused()) ticks_due = 0.0;
  }
  // After a reset the tick counter starts again: count from there.
  const long after = session.world().tick();
  return after >= before ? after - before : after;
}

}  // namespace dronesim
