// The window's camera inset: the selected drone's onboard camera (a `type: camera` sensor), as
// the sensor last saw it, at its own rate: RGB, depth as grey or segmentation in colours, chosen
// on the inset. Drawn as an ImGui window over the 3D view's upper left; its image is a GL texture
// refreshed only when the camera has a new frame or the channel changes.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "render/onboard.hpp"

namespace dronesim {

class CameraInset {
 public:
  enum class Channel { rgb, depth, segmentation };

  CameraInset(const OnboardCameras& cameras, const Scene& scene) : cameras_(&cameras), ids_(segmentation_ids(scene)) {}
  ~CameraInset();
  CameraInset(const CameraInset&) = delete;
  CameraInset& operator=(const CameraInset&) = delete;

  /// Between ImGui::NewFrame and ImGui::Render, with the window's GL context current: the inset
  /// for `drone` (nothing when it has no camera, or the inset was closed).
  void draw(std::size_t drone);

  const OnboardCameras& cameras() const { return *cameras_; }
  bool shown = true;  ///< the inset's close button clears it; the panel's sensor list sets it again
  /// The camera (index into OnboardCameras::images()) shown and its channel, after draw().
  std::size_t camera() const { return camera_; }
  Channel channel() const { return channel_; }
  void set_channel(Channel c) { channel_ = c; }
  /// Where the last draw() put the image: its top left in ImGui's pixels, and screen pixels per
  /// sensor pixel (nothing drawn: scale 0).
  struct Placement {
    float x = 0, y = 0, scale = 0;
  };
  Placement placement() const { return placement_; }

 private:
  void upload(const CameraImage& image);

  const OnboardCameras* cameras_;
  std::vector<SegmentationId> ids_;  ///< names for the segmentation's ids
  unsigned texture_ = 0;             ///< GLuint
  std::size_t camera_ = static_cast<std::size_t>(-1);
  Channel channel_ = Channel::rgb;
  // What the texture holds now.
  std::size_t uploaded_camera_ = static_cast<std::size_t>(-1);
  long uploaded_samples_ = -1;
  Channel uploaded_channel_ = Channel::rgb;
  Placement placement_;
};

}  // namespace dronesim
