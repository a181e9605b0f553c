// The panel drawn without a window: an ImGui context on the OpenGL3 backend in whatever GL
// context is current (EGL headless), for `dronesim run --frames DIR --gui-overlay` and the
// panel's golden image. No mouse: the panel shows state; input comes from scripted events.
#pragma once

#include <memory>

#include "gui/panel.hpp"

struct ImGuiContext;

namespace dronesim {

class PanelOverlay {
 public:
  explicit PanelOverlay(Interaction& input);
  ~PanelOverlay();
  PanelOverlay(const PanelOverlay&) = delete;
  PanelOverlay& operator=(const PanelOverlay&) = delete;

  /// Builds and draws the panel into the bound framebuffer of width x height pixels;
  /// `dt` is the time since the last frame (ImGui's animations), s.
  void draw(int width, int height, double dt);
  LoopState& loop() { return loop_; }

 private:
  Panel panel_;
  LoopState loop_;
  ImGuiContext* context_ = nullptr;
};

/// Marks the snapshot's selected drones as the interaction has them.
void mark_selection(Snapshot& snapshot, const Interaction& input);

}  // namespace dronesim
