#include "render/capture.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace dronesim {

FrameCapture::FrameCapture(const Scene& scene, const RenderOptions& options, std::string frames_dir, std::string video_path, double fps)
    : scene_(&scene), renderer_(options, default_mesh_dir()), frames_dir_(std::move(frames_dir)), video_path_(std::move(video_path)) {
  std::fprintf(stderr, "dronesim: OpenGL through %s\n", gl_.describe().c_str());
  if (!frames_dir_.empty()) std::filesystem::create_directories(frames_dir_);
  if (!video_path_.empty()) {
    const std::string ffmpeg = find_on_path("ffmpeg");
    if (ffmpeg.empty()) throw std::runtime_error("--video needs ffmpeg on PATH (apt-get install ffmpeg)");
    const std::filesystem::path target(video_path_);
    video_tmp_ = (target.parent_path() / (".part." + target.filename().string())).string();
    std::ostringstream cmd;
    cmd << "'" << ffmpeg << "' -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " << options.width << "x" << options.height << " -r " << fps
        << " -i - -pix_fmt yuv420p '" << video_tmp_ << "'";
    ffmpeg_ = ::popen(cmd.str().c_str(), "w");
    if (!ffmpeg_) throw std::runtime_error("cannot start ffmpeg");
  }
}

FrameCapture::~FrameCapture() {
  if (ffmpeg_) {
    ::pclose(ffmpeg_);
    std::filesystem::remove(video_tmp_);
  }
}

void FrameCapture::frame(const Session& session, long index) {
  Snapshot snap = take_snapshot(session.world());
  trails_.record(snap, scene_->camera.trail_seconds);
  const int w = renderer_.options().width, h = renderer_.options().height;
  const Camera camera = view_ ? view_(snap) : Camera::from_scene(scene_->camera, snap, *scene_, w, h);
  renderer_.draw(snap, camera, scene_->camera);
  if (overlay_) {
    renderer_.bind_framebuffer();
    overlay_(w, h);
  }
  const Image img = renderer_.read_back();
  if (!frames_dir_.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06ld.png", index);
    write_png(frames_dir_ + name, img);
  }
  if (ffmpeg_ && std::fwrite(img.rgb.data(), 1, img.rgb.size(), ffmpeg_) != img.rgb.size()) {
    throw std::runtime_error("ffmpeg stopped taking frames");
  }
}

void FrameCapture::finish() {
  if (!ffmpeg_) return;
  const int status = ::pclose(ffmpeg_);
  ffmpeg_ = nullptr;
  if (status != 0) {
    std::filesystem::remove(video_tmp_);
    throw std::runtime_error("ffmpeg failed writing " + video_path_);
  }
  std::filesystem::rename(video_tmp_, video_path_);
}

}  // namespace dronesim
