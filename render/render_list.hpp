// What one view of a snapshot draws, built without OpenGL (MuJoCo's abstract scene,
// mjv_updateScene): the sun's light and its shadow-map projection, the instances of each mesh
// with their level of detail, the part of the ground that can be in shadow, and the lines
// (trails, waypoint paths, the wind arrow). Renderer::draw uploads it and runs the GL passes;
// the onboard cameras build one per view from the same snapshot.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "engine/scene.hpp"
#include "engine/snapshot.hpp"
#include "render/camera.hpp"

namespace dronesim {

/// One instance of a mesh: model matrix (column-major), colour, emissive factor (the GPU layout).
struct Instance {
  float model[16];
  float color[3];
  float emissive;
};
static_assert(sizeof(Instance) == 20 * sizeof(float));

/// The instance groups, by mesh. The view draws `groups`; the shadow pass draws `shadow_groups`,
/// the casters at the detail the shadow map resolves (markers cast none). The *Lo groups are the
/// middle level of detail (the *_lo meshes).
enum RenderGroup {
  kBody,
  kArm,
  kMotor,
  kProp,
  kBodyLo,
  kMotorLo,
  kPropLo,
  kStar,
  kObstacleBox,       ///< the unit cube, scaled to each box
  kObstacleCylinder,  ///< radius 1, height 1 along z
  kObstacleSphere,    ///< radius 1
  kRenderGroups
};

struct TriangleMesh;
/// An instance of an obstacle's own mesh (drawn and shadowed like the groups).
struct MeshInstance {
  std::shared_ptr<const TriangleMesh> mesh;
  Instance instance;
};

/// A polyline or a set of segments in one colour, world coordinates.
struct LineBatch {
  bool strip = true;  ///< a connected strip (else independent segments, two points each)
  Eigen::Vector3f colour = Eigen::Vector3f::Zero();
  std::vector<float> points;  ///< x, y, z per point
};

/// Text at a point of the view (the window draws it with ImGui; headless frames draw none).
struct Label {
  Eigen::Vector3f at = Eigen::Vector3f::Zero();  ///< world, m
  Eigen::Vector3f colour = Eigen::Vector3f::Ones();
  std::string text;
};

struct RenderList {
  Eigen::Vector3f eye = Eigen::Vector3f::Zero();                   ///< the camera's position
  Eigen::Matrix4f view_proj = Eigen::Matrix4f::Identity();         ///< projection * view
  Eigen::Vector3f light_dir = Eigen::Vector3f::UnitZ();            ///< the sun's direction (pointing down)
  Eigen::Matrix4f light_vp = Eigen::Matrix4f::Identity();          ///< the shadow map's projection * view
  float light_radius = 1.0f;                                       ///< half the shadow map's side, m
  std::array<std::vector<Instance>, kRenderGroups> groups;         ///< the view's instances per mesh group
  std::array<std::vector<Instance>, kRenderGroups> shadow_groups;  ///< the shadow map's (with shadows)
  std::vector<MeshInstance> meshes;                                ///< obstacles with meshes of their own
  bool ground = false;                                             ///< draw the ground plane
  bool sky = true;                                                 ///< draw the sky (else the clear colour stays)
  /// The fraction of the view's height, from its bottom, under which the ground covers every
  /// pixel (the sky pass is scissored to the rest); 0 where that is not known (a rolled camera).
  float sky_from = 0.0f;
  Eigen::Vector3f clear_colour{0.8f, 0.86f, 0.92f};
  bool shadows = false;  ///< run the shadow pass
  /// Squares of the ground (x0, y0, x1, y1, m), one per drone and obstacle, that can be in its
  /// shadow; none without shadows. Outside them the shadow lookup would return 1 exactly.
  std::vector<Eigen::Vector4f> shadow_footprints;
  /// The parts of the shadow map (x0, y0, x1, y1 in its normalised coordinates, [-1, 1]) that
  /// the passes can read, one per caster, footprint and star (which are lit too), each with the
  /// PCF kernel's reach; and their bounding rectangle. The shadow pass clears only the parts and
  /// draws only within the rectangle; the rest of the map is never read.
  std::vector<Eigen::Vector4f> shadow_parts;
  Eigen::Vector4f shadow_region{-1.0f, -1.0f, 1.0f, 1.0f};
  std::vector<LineBatch> lines;  ///< trails, waypoint paths, the wind and push arrows
  std::vector<Label> labels;     ///< the wind arrow's, the targets', the pushes'
  /// Drones whose arm spans under kMarkerPixels on screen (specks), the window rings them: all of
  /// them up to kMaxMarkers, else the selected ones.
  std::vector<Label> markers;
};

/// What the list depends on besides the snapshot and the camera.
struct RenderListOptions {
  int height = 480;        ///< the view's height, pixels (for the on-screen size of a drone)
  int shadow_size = 2048;  ///< shadow map, texels a side
  int skip_drone = -1;     ///< a drone left out (an onboard camera's own), or -1
  bool overlays = true;    ///< crash crosses, push arrows, labels and markers (not in onboard views)
  /// Segmentation: every part in its id's colour (id_colour), unlit; the ground as id 1, the
  /// sky (the clear colour) 0; no lines, no shadows.
  bool segmentation = false;
};

/// The colour a segmentation id is drawn in: r + 256 g + 65536 b = id (8 bits a channel).
Eigen::Vector3f id_colour(int id);

/// The ground plane's half width, m (a square about the origin at z = 0).
inline constexpr float kGroundHalf = 200.0f;

/// A drone whose arm spans fewer pixels than this is drawn as hub and arms only.
inline constexpr double kDetailPixels = 6.0;
/// Under this (and from kDetailPixels) its body, motors and propellers are the low-polygon
/// meshes (316 triangles a drone against 1,336): at that size they show the same outline.
inline constexpr double kMidDetailPixels = 24.0;
/// A drone whose arm spans fewer pixels than this is ringed by a marker in the window...
inline constexpr double kMarkerPixels = 5.0;
/// ...while there are at most this many such specks; beyond, only the selected drones are.
inline constexpr std::size_t kMaxMarkers = 16;
/// Targets are labelled with their drone's name for scenes of up to this many drones (else only
/// the selected drones' targets are).
inline constexpr std::size_t kLabelAllTargets = 8;
/// A push arrow is this long per weight of the drone pushed, m (at most 4 weights' length).
inline constexpr float kPushArrowPerWeight = 0.5f;
/// A propeller whose radius spans fewer shadow-map texels than this (the PCF kernel's width)
/// leaves its motors and propellers out of the shadow pass. Above it, a drone whose arm spans
/// fewer texels than kMidDetailPixels casts its shadow with the low-polygon meshes.
inline constexpr double kShadowDetailTexels = 3.0;

RenderList build_render_list(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look, const RenderListOptions& options);

class World;
class SensorSystem;
/// The window's view of the selected drones' sensors: each range finder's ray to what it hit
/// (green; grey to max_range on a miss) and each lidar's last scan as small crosses at its points.
void add_sensor_lines(RenderList& list, const World& world, const SensorSystem& sensors, const std::vector<char>& selected);

}  // namespace dronesim
