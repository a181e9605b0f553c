// `dronesim gui`: a GLFW window (OpenGL 3.3 core) with the 3D view on the left and the ImGui
// panel on the right. The loop follows ImGui's order (poll events, new frame, panels, render,
// swap); mouse and keys reach the 3D view only when ImGui does not want them, and become input
// events for the Interaction, like scripted ones. The session steps at its fixed rate, as many
// ticks per frame as real time times the speed asks (or as fit in a frame's budget, "as fast as
// possible"); drawing reads a snapshot and never changes the physics.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "engine/scene.hpp"

namespace dronesim {

struct GuiOptions {
  int width = 1280;  ///< window, pixels
  int height = 800;
  long max_frames = -1;               ///< stop after this many frames (-1: when closed)
  std::string screenshot;             ///< PNG of the window after the last frame
  std::string record;                 ///< input recording (JSON lines) for `run --replay`
  std::string out_dir;                ///< telemetry.csv and summary.json, as `run` writes them
  std::optional<std::uint64_t> seed;  ///< overrides the scene's
  double speed = 1.0;                 ///< real-time factor asked for
  double render_scale = 0.0;          ///< 3D view resolution / window's, (0, 1]; 0: automatic (see LoopState)
  /// Asked once per frame: true ends the run as an interrupted one (SIGINT / SIGTERM in the app):
  /// the files are completed up to that tick and the summary says "interrupted": true.
  std::function<bool()> interrupted;
};

/// Opens the window and runs until it is closed (or max_frames). Prints the frame rate at the
/// end. Throws std::runtime_error when there is no display or no OpenGL 3.3.
int run_window(const Scene& scene, const GuiOptions& options);

}  // namespace dronesim
