#include "gui/display_lost.hpp"

#include <X11/Xlib.h>
#include <unistd.h>

#include <cstdio>
#include <utility>

namespace dronesim {
namespace {

std::function<void()>& finisher() {
  static std::function<void()> f;
  return f;
}

int io_error(Display*) {
  std::fputs(
      "dronesim: the window's display connection was lost (the window was killed from outside, or the X server went); "
      "completing the files\n",
      stderr);
  if (finisher()) {
    // Once: a second I/O error while finishing must not finish again.
    const std::function<void()> f = std::exchange(finisher(), {});
    f();
  }
  std::fflush(stdout);
  std::fflush(stderr);
  _exit(1);  // not exit(): static destructors would talk to the dead connection
}

}  // namespace

void on_display_lost(std::function<void()> finish) {
  finisher() = std::move(finish);
  XSetIOErrorHandler(finisher() ? io_error : nullptr);
}

}  // namespace dronesim
