// The interaction layer: input events (from the GLFW window, from a scene's scripted events, or
// from a replayed recording) become Session commands, through this one class. It owns what the
// input acts on but the physics does not: the selection, the view camera (orbit, pan, zoom,
// follow) and the click plane. It records what it handled, with session ticks, so that
// `dronesim run --replay FILE` drives the same commands at the same ticks.
//
// Clicks: the ray through the pixel meets the horizontal plane at the first selected drone's
// target altitude (or, with `ground` picking, the ground under the cursor, keeping the target
// altitude); every selected drone moves by the same offset. Shift-click appends a waypoint.
// A click within reach of a drone selects it instead (shift: adds it).
#pragma once

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/input.hpp"
#include "engine/session.hpp"
#include "render/camera.hpp"

namespace dronesim {

class Interaction final : public TickListener {
 public:
  /// The view starts as the scene's camera at width x height pixels; the first drone is selected.
  Interaction(Session& session, int width, int height);
  ~Interaction() override;

  /// Handles one event now: its commands apply at the session's next tick boundary.
  /// Returns "" or why it was refused (the reason is also kept in last_error()).
  std::string handle(InputEvent event);

  /// Events to deliver at their ticks (session ticks): a scene's script or a recording.
  void add_script(std::vector<InputEvent> events);
  void before_tick(Session& session) override;
  bool has_pending_input() const override { return next_script_ < script_.size(); }

  /// Writes every handled event to `path` (JSON lines); close_recording() adds the end tick.
  void record_to(const std::string& path);
  void close_recording();

  const std::vector<char>& selected() const { return selected_; }
  std::vector<std::size_t> selection() const;
  /// The view camera now (scene camera until the person moves it).
  Camera camera() const;
  /// The same, with the snapshot about to be drawn (saves taking a second one).
  Camera camera(const Snapshot& snapshot) const;
  void set_viewport(int width, int height);
  bool ground_picking() const { return ground_picking_; }
  bool following() const { return follow_; }
  /// The F1 (or H) overlay listing every key and mouse action is shown.
  bool help_shown() const { return help_; }
  /// A person has clicked in the view (the start-up hint then goes).
  bool clicked() const { return clicked_; }
  /// Half the size of what the scene holds (drones' starts, targets), m, at least kMinExtent:
  /// the camera's limits scale with it, as MuJoCo's do with the model's extent.
  double scene_extent() const { return extent_; }
  static constexpr double kMinExtent = 5.0;           ///< m
  static constexpr double kMinEyeHeight = 0.05;       ///< m above the ground: never under it
  static constexpr double kOrbitRadPerPixel = 0.008;  ///< rad per pixel of right drag
  static constexpr double kMaxPitch = 1.45;           ///< rad: short of straight down, where yaw is undefined
  static constexpr double kZoomPerNotch = 0.88;       ///< distance factor per wheel notch
  static constexpr double kMinDistance = 0.2;         ///< m
  const std::string& last_error() const { return last_error_; }
  /// A notice for the person (a click ended a trajectory, a scripted event replaced a target they
  /// set, a screenshot was written): the latest, with the session's wall time it was made at.
  const std::string& note() const { return note_; }
  double note_time() const { return note_time_; }
  void set_note(std::string text);
  /// The drone whose body the ray through `pixel` passes nearest in front of the camera (within
  /// reach of its centre), if any.
  std::optional<std::size_t> pick(const Camera& camera, const Eigen::Vector2d& pixel) const;
  /// The configuration the panel shows for drone i: the last one it asked for that the world took.
  const ctrl::ControllerConfig& config(std::size_t i) {
    refresh();
    return configs_[i];
  }
  Session& session() { return *session_; }

  /// What the `p` key does to each selected drone: a velocity change (m/s, world frame) over
  /// push_duration, i.e. a force m dv / duration.
  Eigen::Vector3d push_delta_v = Eigen::Vector3d(2.0, 0.0, 0.0);
  double push_duration = 0.2;  ///< s

 private:
  static constexpr long kShownRefusals = 5;  ///< scripted inputs refused with a line each; the rest are counted
  long refused_ = 0;
  std::string click(const InputEvent& e);
  std::string key(const std::string& name);
  std::string set(const InputEvent& e);
  void drag(const InputEvent& e);
  void wheel(const InputEvent& e);
  void clamp_look_at();        ///< on or above the ground, within a few extents of the scene
  void centre_on_selection();  ///< key c (and a double click on a drone)
  void user_camera();          ///< takes over the view from the scene camera
  void reset_view();           ///< back to the scene's camera (key v)
  void record(const InputEvent& e);
  void notice_scripted_events(Session& session);
  void refresh();  ///< when stale, reads targets, queues, configurations and wind back from the world
  int drone_index(const std::string& name) const { return session_->scene().drone_index(name); }

  Session* session_;
  int width_, height_;
  std::vector<char> selected_;
  std::vector<ctrl::ControllerConfig> configs_;
  std::vector<std::vector<Eigen::Vector3d>> plan_;  ///< per drone: target, then queued waypoints
  WindDesc wind_;
  int submitted_ = 0;    ///< commands submitted since the last tick boundary
  bool stale_ = true;    ///< the world may have moved on from plan_, configs_, wind_
  bool paused_ = false;  ///< what the last pause toggle asked for
  bool ground_picking_ = false;
  bool follow_ = false;
  bool help_ = false;
  bool clicked_ = false;
  double extent_ = kMinExtent;
  // User camera: orbit about `look_at_` at `distance_`, angles in rad (z up).
  bool user_camera_ = false;
  Eigen::Vector3d look_at_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0, pitch_ = 0.0, distance_ = 5.0;
  std::vector<InputEvent> script_;
  std::size_t next_script_ = 0;
  std::unique_ptr<std::ofstream> recording_;
  std::string last_error_;
  std::string note_;
  double note_time_ = -1e300;
  std::vector<char> commanded_;  ///< per drone: the person has set its target (scripted ones may replace it)
  bool wind_set_ = false;        ///< the person has set the wind
  std::size_t events_seen_ = 0;  ///< the world's scripted events already looked at
};

/// Reads a recording written by Interaction::record_to; `end_tick` gets its last tick.
/// Throws InputError (FILE:LINE:COL: FIELD: ...) on a malformed file: not a regular file (or
/// over kMaxRecordingBytes), made on another scene than `scene_name` (when given), ticks that
/// are negative or go backwards, an end tick before the last event or past kMaxTicks.
std::vector<InputEvent> read_recording(const std::string& path, long& end_tick, const std::string& scene_name = "");
inline constexpr std::uintmax_t kMaxRecordingBytes = 256u << 20;

}  // namespace dronesim
