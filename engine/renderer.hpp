// Off-screen renderer (OpenGL 3.3 core, into a framebuffer object of fixed size).
// Draws the ground with a 1 m grid, a sky gradient, each drone from the meshes in
// assets/meshes/ (hub, one arm + motor + propeller per rotor, placed at the model's rotor
// positions and scaled by its arm length; propellers turned to their integrated angle), each in
// its own colour, shadows from one directional light, an orange target star per drone, optional
// trails of recent positions and a wind arrow. Needs a current GL context (HeadlessGl or GLFW).
#pragma once

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "engine/image.hpp"
#include "engine/world.hpp"

namespace dronesim {

struct RenderOptions {
  int width = 640;   ///< pixels
  int height = 480;  ///< pixels
};

class Renderer {
 public:
  Renderer(const RenderOptions& options, const std::string& mesh_dir);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the world as seen by `camera` at the world's current time and reads it back.
  Image render(const World& world, const CameraDesc& camera);
  const RenderOptions& options() const { return options_; }

 private:
  struct Gpu;
  void remember_positions(const World& world, double keep_seconds);

  RenderOptions options_;
  std::unique_ptr<Gpu> gpu_;
  std::vector<std::deque<Eigen::Vector3f>> trails_;  ///< per drone, oldest first
  std::vector<std::deque<double>> trail_times_;      ///< when each trail point was taken, s
  double last_trail_time_ = -1.0;
};

/// Folder holding the meshes: $DRONESIM_ASSETS/meshes, else the source tree's assets/meshes.
std::string default_mesh_dir();

}  // namespace dronesim
