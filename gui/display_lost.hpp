// What happens when the X display connection breaks under the window (the window killed from
// outside, `xkill`, the X server gone): Xlib then calls its I/O error handler, after which the
// process must end (Xlib exits if the handler returns; the connection cannot be used again).
// The handler installed here first runs `finish` (the window completes its files), then ends
// the process with exit status 1. Kept in its own file: Xlib's macros (None, Bool, Status)
// stay out of the rest of the window's code.
#pragma once

#include <functional>

namespace dronesim {

/// Installs the handler; `finish` replaces any earlier one. An empty function uninstalls it.
void on_display_lost(std::function<void()> finish);

}  // namespace dronesim
