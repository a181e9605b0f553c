// A headless OpenGL 3.3 core context through EGL (no window, no display server).
// Platforms tried in order: EGL device (GPU machines), Mesa surfaceless, the default display.
// GL entry points come from libepoxy, so the same build also serves a GLFW window.
#pragma once

#include <string>

namespace dronesim {

/// Under the sanitizers (DRONESIM_SANITIZE), keeps the GL driver libraries mapped until the
/// process ends; otherwise nothing. libglvnd and Mesa dlclose the vendor and gallium libraries
/// at exit, before LeakSanitizer looks: memory the drivers still point to from their globals
/// (112 bytes, two callocs at driver start-up) then looks leaked, with "<unknown module>"
/// frames that no suppression can name. dlopen with RTLD_NOLOAD | RTLD_NODELETE only pins an
/// already-loaded library. Call it once a context is current.
void pin_gl_drivers();

class HeadlessGl {
 public:
  /// Creates and makes current a context; throws std::runtime_error with every attempt's reason.
  HeadlessGl();
  ~HeadlessGl();
  HeadlessGl(const HeadlessGl&) = delete;
  HeadlessGl& operator=(const HeadlessGl&) = delete;

  const std::string& platform() const { return platform_; }  ///< which platform worked
  std::string describe() const;                              ///< "platform: vendor | renderer | version"

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string platform_;
};

}  // namespace dronesim
