// The Dear ImGui panel: drone list and selection, target, controller and attitude law, gains
// (slider and typed value for every field, refused values shown with their reason), LQR
// weights, world (wind, push, pause, step, reset, speed), live plots of the last 10 s, the
// step metrics of the last target change, and the closed-loop poles at hover. Every change
// goes through the Interaction as an input event, so it is validated, recorded and replayable.
// Built between ImGui::NewFrame and ImGui::Render; knows nothing of GLFW.
#pragma once

#include <complex>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "gui/interaction.hpp"

namespace dronesim {

/// What the panel shows and sets about the loop around it (not part of the simulation).
struct LoopState {
  double fps = 0.0;          ///< frames per second drawn
  double rtf = 0.0;          ///< simulated seconds per wall-clock second
  double speed = 1.0;        ///< asked-for real-time factor (0.1 .. 10)
  bool as_fast_as_possible = false;
  bool quit = false;         ///< set by the Quit button
  /// The 3D view is drawn at this fraction of the window's resolution and scaled up (the panel
  /// stays sharp). With auto_scale (the default on software GL, where the fill rate is what
  /// costs) it follows the frame rate towards kTargetFps; --render-scale or the panel fixes it.
  double render_scale = 1.0;
  bool auto_scale = false;
  bool software_gl = false;  ///< GL_RENDERER names llvmpipe or softpipe
  static constexpr double kTargetFps = 30.0;
  static constexpr double kMinScale = 0.5;
};

/// The next automatic render scale from the last frame rate: down in proportion to the shortfall
/// (the cost follows the pixel count, the square of the scale) when under 0.9 kTargetFps, up by
/// 0.05 when over 1.5 kTargetFps; within [kMinScale, 1], in steps of 0.05 (so the framebuffer is
/// not re-made every frame).
double next_render_scale(double scale, double fps);

class Panel {
 public:
  static constexpr float kWidth = 430.0f;  ///< pixels, at the right edge of the window

  explicit Panel(Interaction& input);

  /// Extends the plots with the world's current state (call once per drawn frame).
  void sample();
  /// Builds the panel for a window of width x height pixels.
  void draw(int width, int height, LoopState& loop);

 private:
  struct History {
    std::deque<float> t, x, y, z, xr, yr, zr, tilt, att_err, thrust, w[4];
  };
  void drones_section();
  void view_overlay(int view_width);
  void target_section(std::size_t focus);
  void controller_section(std::size_t focus);
  void world_section(LoopState& loop);
  void plots_section(std::size_t focus);
  void metrics_section(std::size_t focus, LoopState& loop);
  void poles_section(std::size_t focus);
  void keys_section();
  /// One field: a slider per component and a typed value (Enter applies); the error under it.
  void field(const char* label, const std::string& name, const FieldValue& current, float lo, float hi, bool log = false);
  /// Sends a set event for each selected drone (or the world); keeps the first refusal.
  void set(const std::string& name, const FieldValue& value);
  void key(const char* name);
  std::size_t focus() const;

  Interaction* in_;
  std::map<std::string, std::string> typed_;   ///< edit buffers, by field
  std::map<std::string, std::string> errors_;  ///< refusals, by field
  std::string active_;                         ///< the field being typed into
  std::size_t last_focus_ = 0;                 ///< the drone the fields above belong to
  History hist_;
  std::size_t hist_drone_ = static_cast<std::size_t>(-1);
  double hist_last_t_ = -1.0;
  std::vector<double> poles_key_;
  std::vector<std::complex<double>> poles_;
};

/// The closed-loop eigenvalues at hover of a controller configuration on a vehicle.
std::vector<std::complex<double>> closed_loop_poles(const ctrl::ControllerConfig& config, const ctrl::VehicleParams& vehicle);

}  // namespace dronesim
