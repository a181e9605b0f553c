// Input events: what a person does in the window (click, drag, wheel, key, a panel widget set
// to a value), what a scene scripts, and what a recording replays. All three go through one
// interaction layer (gui/interaction.hpp), which turns them into Session commands.
// Pixels: origin at the top left, y down, in the view's own size (default 640 x 480).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace dronesim {

/// A value for a tunable field: numbers (a scalar, a vector, 0/1 for switches) or a name.
struct FieldValue {
  std::vector<double> numbers;
  std::string text;
};

/// The camera a click was made with (recordings carry it, so a replay casts the same ray).
struct CameraPose {
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();     ///< m
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< m
  double fov_deg = 60.0;
  int width = 640;   ///< pixels
  int height = 480;  ///< pixels
};

struct InputEvent {
  enum class Kind { click, drag, wheel, key, set, select, push };
  Kind kind = Kind::click;
  long tick = 0;                                    ///< session tick it applies at
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  ///< click: where, pixels
  bool shift = false;                               ///< click: append a waypoint (or add to the selection)
  int button = 1;                                   ///< drag: 1 right (orbit), 2 middle (pan)
  Eigen::Vector2d delta = Eigen::Vector2d::Zero();  ///< drag: pixels moved
  double wheel = 0.0;                               ///< wheel: notches, + zooms in
  bool at_cursor = false;                           ///< wheel: zoom towards `pixel` (else the look-at point)
  std::string key;                                  ///< key: name (known_keys())
  std::string drone;                                ///< set / push: drone name ("" for world fields)
  std::string field;                                ///< set: field name (engine/tunable.hpp)
  FieldValue value;                                 ///< set
  std::vector<std::string> names;                   ///< select: drone names
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< push: N, world frame
  double duration = 0.0;                            ///< push: s
  std::optional<CameraPose> camera;                 ///< click: the camera used (recordings)
};

/// A key that input events may use: its name in events and recordings, how the window's help
/// writes it, and what it does. The one table of keys: scene checks, the window's key map, the
/// interaction's dispatch (gui/interaction.cpp) and the help overlay all read it.
struct KeyInfo {
  const char* name;   ///< "space", "period", "r", ...
  const char* label;  ///< "Space", ". (period)", "R", ...
  const char* does;
};
const std::vector<KeyInfo>& key_table();
/// The names of key_table(), in its order.
const std::vector<std::string>& known_keys();

}  // namespace dronesim
