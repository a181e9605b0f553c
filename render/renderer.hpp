// Off-screen renderer (OpenGL 3.3 core, into a framebuffer object of its size).
// Draws a Snapshot (never the live World): the ground with a 1 m grid, a sky gradient, each
// drone from the meshes in assets/meshes/ (hub, one arm + motor + propeller per rotor, placed at
// the model's rotor positions and scaled by its arm length; propellers turned to their
// integrated angle), each in its own colour, shadows from one directional light, an orange
// target star per drone (waypoints smaller, joined by a line), optional trails and a wind arrow.
// Parts are drawn instanced: one draw call per mesh and pass, whatever the number of drones.
// Needs a current GL context (HeadlessGl or a GLFW window).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/snapshot.hpp"
#include "engine/world.hpp"
#include "render/camera.hpp"
#include "render/render_list.hpp"
#include "render/image.hpp"

namespace dronesim {

struct RenderOptions {
  int width = 640;         ///< pixels
  int height = 480;        ///< pixels
  int shadow_size = 2048;  ///< shadow map, pixels a side (the window uses 1024: llvmpipe fills it every frame)
};

class Renderer {
 public:
  Renderer(const RenderOptions& options, const std::string& mesh_dir);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws the snapshot into the renderer's framebuffer (left bound, so that a panel can be
  /// drawn over it before read_back). `look` gives what to show (shadows, targets, trails, wind).
  void draw(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look);
  /// The same in two steps: the view's render list (no GL), then its passes (the window reads
  /// the list's labels and markers to draw them over the view).
  RenderList render_list(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look) const;
  void draw(const RenderList& list, bool shadow_map_drawn = false);
  /// The same passes straight into the window's default framebuffer, its lower left width x
  /// height pixels (the list built for that size): the window's view at render scale 1, which
  /// saves the copy blit_to_window makes (2.4 ms of a frame at 1280x800 on llvmpipe).
  void draw_to_window(const RenderList& list, int width, int height, bool shadow_map_drawn = false);
  /// The shadow map alone (and the list's instances uploaded), ahead of the `draw` or
  /// `draw_to_window` of the same list that says `shadow_map_drawn`. On llvmpipe a draw that
  /// samples a texture waits until the scenes writing it are rasterised: drawn and flushed
  /// first, the map is rasterised while the caller does other work (the window builds its panel).
  void draw_shadow_map(const RenderList& list);
  /// The framebuffer's pixels, top row first.
  Image read_back() const;
  /// The depth buffer's values in [0, 1] (1: nothing drawn), top row first.
  std::vector<float> read_depth() const;
  /// Binds the framebuffer and sets the viewport to it (for drawing an overlay).
  void bind_framebuffer() const;
  /// Copies the framebuffer to the window's default framebuffer (width x height pixels),
  /// scaling it bilinearly if the sizes differ.
  void blit_to_window(int width, int height) const;
  /// New framebuffer size, pixels.
  void resize(int width, int height);

  /// draw + read_back.
  Image render(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look);
  /// Snapshot of the world (with this renderer's trails) seen by the scene's camera.
  Image render(const World& world, const CameraDesc& look);
  const RenderOptions& options() const { return options_; }

 private:
  /// The passes into framebuffer `target` (0: the window's), width x height from its lower left:
  /// the shadow map (with the instances' upload) and or the view.
  enum Passes { kShadowMapPass = 1, kViewPass = 2, kAllPasses = 3 };
  void draw_passes(const RenderList& list, unsigned target, int width, int height, int passes);
  struct Gpu;
  void make_framebuffer();

  RenderOptions options_;
  std::unique_ptr<Gpu> gpu_;
  Trails trails_;
  std::vector<float> vertex_scratch_;  ///< vertices rebuilt each frame: the shadow map's cleared parts, then the ground
};

/// Folder holding the meshes: $DRONESIM_ASSETS/meshes, else the source tree's assets/meshes.
std::string default_mesh_dir();

}  // namespace dronesim
