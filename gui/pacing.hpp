// How far the window's simulation advances in one frame (no display needed, so it is tested
// without one). Real time: as many whole ticks as the frame's wall time times the speed asks,
// carrying the fraction to the next frame; the frame's wall time is capped (a stall, a window
// drag) so a long frame does not bring a burst of ticks; when the ticks take longer than a frame's
// budget the simulation runs slower than asked rather than freezing the window. "As fast as
// possible": ticks until the frame's budget is spent. Paused: one step(), which applies what was
// asked (resume, a single step) and nothing else.
#pragma once

#include <functional>

#include "engine/session.hpp"

namespace dronesim {

struct Pacing {
  static constexpr double kMaxFrameSeconds = 0.1;  ///< a frame's wall time counts for at most this
  static constexpr double kRealTimeBudget = 0.05;  ///< s of ticks per frame at real time (20 fps at worst)
  static constexpr double kFastBudget = 0.014;     ///< s of ticks per frame as fast as possible (~60 fps)
  static constexpr long kClockEvery = 64;          ///< ticks between looks at the clock (it costs a syscall)

  double speed = 1.0;  ///< real-time factor asked for
  bool as_fast_as_possible = false;
  double ticks_due = 0.0;  ///< the fraction of a tick carried to the next frame

  /// Advances `session` for a frame that took `wall_dt` s; `clock` gives the wall time now (s).
  /// Returns the ticks the world advanced.
  long advance(Session& session, double wall_dt, const std::function<double()>& clock);
};

}  // namespace dronesim
