// Frame capture for `dronesim run --frames DIR` (numbered PNGs) and `--video FILE` (raw frames
// piped to ffmpeg, which must be on PATH). Owns the headless GL context and the renderer.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "config/assets.hpp"  // find_on_path
#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include "engine/runner.hpp"

namespace dronesim {

class FrameCapture final : public FrameSink {
 public:
  /// frames_dir or video_path may be empty. Throws std::runtime_error (no GL, no ffmpeg, I/O).
  FrameCapture(const Scene& scene, const RenderOptions& options, std::string frames_dir, std::string video_path, double fps);
  ~FrameCapture() override;

  void frame(const Session& session, long index) override;
  void finish() override;
  const HeadlessGl& gl() const { return gl_; }

  /// The camera for a frame (default: the scene's) and what marks the snapshot (e.g. selection).
  void set_view(std::function<Camera(Snapshot&)> view) { view_ = std::move(view); }
  /// Drawn into the frame after the scene, before read-back (e.g. the GUI panel), at w x h.
  void set_overlay(std::function<void(int w, int h)> overlay) { overlay_ = std::move(overlay); }

 private:
  const Scene* scene_;
  HeadlessGl gl_;
  Renderer renderer_;
  std::string frames_dir_;
  std::string video_path_;
  std::string video_tmp_;
  std::FILE* ffmpeg_ = nullptr;
  Trails trails_;
  std::function<Camera(Snapshot&)> view_;
  std::function<void(int, int)> overlay_;
};

}  // namespace dronesim
