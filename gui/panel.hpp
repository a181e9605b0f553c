// The Dear ImGui panel: drone list and selection, target, controller and attitude law, gains
// (slider and typed value for every field, refused values shown with their reason), LQR
// weights, world (wind, push, pause, step, reset, speed), live plots of the last 10 s, the
// step metrics of the last target change, and the closed-loop poles at hover. Every change
// goes through the Interaction as an input event, so it is validated, recorded and replayable.
// Built between ImGui::NewFrame and ImGui::Render; knows nothing of GLFW.
#pragma once

#include <array>
#include <complex>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gui/interaction.hpp"
#include "render/render_list.hpp"

namespace dronesim {

class CameraInset;

/// What the panel shows and sets about the loop around it (not part of the simulation).
struct LoopState {
  double fps = 0.0;    ///< frames per second drawn
  double rtf = 0.0;    ///< simulated seconds per wall-clock second
  double speed = 1.0;  ///< asked-for real-time factor (0.1 .. 10)
  bool as_fast_as_possible = false;
  bool quit = false;  ///< set by the Quit button
  /// The 3D view is drawn at this fraction of the window's resolution and scaled up (the panel
  /// stays sharp). With auto_scale (the default on software GL, where the fill rate is what
  /// costs) it follows the frame rate towards kTargetFps; --render-scale or the panel fixes it.
  double render_scale = 1.0;
  bool auto_scale = false;
  bool software_gl = false;  ///< GL_RENDERER names llvmpipe or softpipe
  /// The window has cleared the panel's strip to panel_backdrop() itself, so the panel leaves out
  /// its background (a textured, blended quad over a third of the window: 1 ms a frame on llvmpipe).
  bool panel_backdrop_cleared = false;
  /// The plots window's background is drawn by the panel, only where the plots (opaque) leave
  /// it showing: the same pixels as ImGui's whole background (false; tested), fewer drawn.
  bool plots_background_around = true;
  static constexpr double kTargetFps = 30.0;
  static constexpr double kMinScale = 0.5;
};

/// The next automatic render scale from the last frame rate: down in proportion to the shortfall
/// (the cost follows the pixel count, the square of the scale) when under 0.9 kTargetFps, up by
/// 0.05 when over 1.5 kTargetFps; within [kMinScale, 1], in steps of 0.05 (so the framebuffer is
/// not re-made every frame).
double next_render_scale(double scale, double fps);

/// What the window draws over the 3D view besides the panel (all in the view's pixels).
struct ViewMarks {
  const RenderList* list = nullptr;                   ///< the view's labels and markers
  Camera camera;                                      ///< the camera the list was built with
  std::optional<Eigen::Vector2d> drag_from, drag_to;  ///< a Ctrl + drag push: drone and cursor
};

/// The panel's width for a window `window_width` pixels wide: about a third of it, within
/// [kMinWidth, kMaxWidth] (and never more than half the window).
float panel_width(int window_width);

/// The panel's background as it showed over the window's old clear colour (the style's WindowBg,
/// alpha blended over (0.1, 0.1, 0.12)): what the window clears the panel's strip to when it draws
/// the background for the panel (LoopState::panel_backdrop_cleared). Needs a current ImGui context.
std::array<float, 3> panel_backdrop();

/// The panel listens to the session (its owner adds it, as the Interaction): the plots take every
/// sample at the telemetry's log rate, however fast frames are drawn (one sample per frame
/// aliased fast dynamics at low frame rates).
class Panel final : public TickListener {
 public:
  static constexpr float kMinWidth = 360.0f, kMaxWidth = 560.0f;  ///< pixels, at the right edge
  static constexpr float kPlotsWidth = 400.0f;  ///< the plots' own window at most, first placed over the view's lower left

  explicit Panel(Interaction& input);
  Panel(const Panel&) = delete;
  Panel& operator=(const Panel&) = delete;

  void before_tick(Session& session) override;
  /// Builds the panel (and the plots window) for a window of width x height pixels.
  void draw(int width, int height, LoopState& loop);
  /// Labels, markers and the push line over the 3D view (between NewFrame and Render).
  void draw_view_marks(const ViewMarks& marks) const;
  /// The window's camera inset, listed with the sensors (none: no onboard cameras).
  void set_camera_inset(CameraInset* inset) { inset_ = inset; }
  /// Samples in the plots now (the last 10 s of the selected drone).
  std::size_t plot_samples() const { return hist_.t.size(); }

 private:
  struct History {
    std::deque<float> t, x, y, z, xr, yr, zr, tilt, att_err, thrust, w[4];
    std::deque<float> imu[3];  ///< the drone's first IMU: specific force x, y, z (empty: it has none)
  };
  void drones_section();
  void view_overlay(int view_width);
  void target_section(std::size_t focus);
  void controller_section(std::size_t focus);
  void world_section(LoopState& loop);
  /// The scene's obstacles, and the first selected drone's sensors with their latest readings.
  void obstacles_section();
  void sensors_section();
  void sample();
  void plots_window(int width, int height, bool background_around);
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
  CameraInset* inset_ = nullptr;
  std::map<std::string, std::string> typed_;   ///< edit buffers, by field
  std::map<std::string, std::string> errors_;  ///< refusals, by field
  std::string active_;                         ///< the field being typed into
  std::size_t last_focus_ = 0;                 ///< the drone the fields above belong to
  History hist_;
  std::size_t hist_drone_ = static_cast<std::size_t>(-1);
  double hist_last_t_ = -1.0;
  std::vector<double> poles_key_;
  std::vector<std::complex<double>> poles_;
  bool show_plots_ = true;
  int plots_placed_w_ = -1, plots_placed_h_ = -1;  ///< the window size the plots window was placed for
};

}  // namespace dronesim
