// Onboard cameras: each drone's `type: camera` sensors (drones/sensor_desc.hpp) drawn from the
// drone's own pose after the ticks they are due, through one GL context: an RGB pass (the scene
// as the window draws it, without target stars, trails, arrows or the drone's own body; shadows
// only if the camera asks), the depth buffer of that pass linearised to metres along the optical
// axis, and a segmentation pass (every part in its id's colour, unlit; 0 sky, 1 ground, then
// obstacles, then drones: Scene::obstacle_id / drone_id). One renderer per image size.
// Files (a camera with `save: true`, or every camera with `run --sensors`), renamed into place
// when the run ends, like the other outputs:
//   DIR/cameras/ids.json                          {"0": {"type": "sky", "name": "sky"}, "1": ..., ...}
//   DIR/cameras/DRONE.SENSOR/rgb_NNNNNN.png       8-bit RGB
//   DIR/cameras/DRONE.SENSOR/depth_NNNNNN.png     16-bit grey, millimetres, 0 = nothing within `far`
//   DIR/cameras/DRONE.SENSOR/seg_NNNNNN.png       16-bit grey, the id of each pixel
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/session.hpp"
#include "render/camera.hpp"
#include "render/gl_context.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace dronesim {

/// The latest frame of one onboard camera.
struct CameraImage {
  const SensorDesc* desc = nullptr;
  std::size_t drone = 0;
  std::string label;  ///< DRONE.SENSOR
  double t = -1.0;    ///< s; -1 before the first frame
  long samples = 0;
  Image rgb;                               ///< when the camera has the rgb channel
  std::vector<float> depth;                ///< m along the optical axis, +inf where nothing is within `far` (depth channel)
  std::vector<std::int32_t> segmentation;  ///< ids (segmentation channel)
};

/// The camera of an onboard sensor on a drone at pose (p_W, q_WB): eye at the mount, looking
/// along the sensor's x axis, its z axis up in the image.
Camera onboard_camera(const SensorDesc& sensor, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB);

/// Which images a view gives (Camera's near and far linearise its depth).
struct ViewChannels {
  bool rgb = true, depth = false, segmentation = false;
};

/// Draws the snapshot from `camera` into `out`'s rgb, depth and segmentation (as asked) with
/// `renderer` (its size must be the camera's): the one path for onboard cameras and
/// Simulation.render. `options.segmentation` is set by this function for its second pass.
void render_views(Renderer& renderer, const Snapshot& snap, const Camera& camera, const CameraDesc& look, RenderListOptions options,
                  const ViewChannels& channels, CameraImage& out);

/// What a segmentation id stands for: "sky", "ground", "obstacle" or "drone", and its name.
struct SegmentationId {
  std::string type, name;
};
/// Every id of the scene, by id (cameras/ids.json holds the same table).
std::vector<SegmentationId> segmentation_ids(const Scene& scene);

/// The depth channel for people: grey, near light (255 - 20 per metre, down to 40 at 10.75 m and
/// beyond), black where nothing is within `far`. Empty without a depth channel.
Image depth_as_grey(const CameraImage& image);
/// The segmentation channel for people: a colour per id (eight, cycling; the sky, 0, black).
Image segmentation_as_colours(const CameraImage& image);

class OnboardCameras final : public TickObserver {
 public:
  struct Options {
    std::string out_dir;    ///< "" writes nothing
    bool save_all = false;  ///< `run --sensors`: every camera's images, not only `save: true` ones
  };
  /// With own_context, a headless EGL context of its own; else one must be current (a
  /// FrameCapture's). Throws std::runtime_error when there is no GL.
  OnboardCameras(const Scene& scene, const Options& options, bool own_context);
  ~OnboardCameras() override;  ///< files not committed are removed
  /// Whether the scene has any camera sensor.
  static bool needed(const Scene& scene);

  void after_tick(const Session& session) override { sample(session.world()); }
  void restart(const Session& session) override { restart(session.world()); }
  /// The cameras due at the world's tick draw (also without a Session: the learning
  /// environments' worlds); restart: none has drawn yet.
  void sample(const World& world);
  void restart(const World& world);
  void commit() override;

  const std::vector<CameraImage>& images() const { return images_; }

 private:
  void capture(const World& world, const Snapshot& snap, CameraImage& image);
  void save(const CameraImage& image) const;
  Renderer& renderer(int width, int height);

  Options options_;
  std::unique_ptr<HeadlessGl> gl_;
  std::map<std::pair<int, int>, std::unique_ptr<Renderer>> renderers_;
  std::vector<CameraImage> images_;
  std::string tmp_dir_;  ///< DIR/cameras.tmp while files are written ("" none)
};

}  // namespace dronesim
