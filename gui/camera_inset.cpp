#include "gui/camera_inset.hpp"

#include <epoxy/gl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dronesim {
namespace {

/// The inset's image width on screen at most (and three quarters of it in height): small sensor
/// images are scaled up (nearest pixel, so their real resolution shows), large ones down.
constexpr float kInsetPixels = 288.0f;

bool has(const SensorDesc& s, CameraInset::Channel c) {
  switch (c) {
    case CameraInset::Channel::rgb:
      return s.rgb;
    case CameraInset::Channel::depth:
      return s.depth;
    case CameraInset::Channel::segmentation:
      return s.segmentation;
  }
  return false;
}

}  // namespace

CameraInset::~CameraInset() {
  if (texture_ != 0) glDeleteTextures(1, &texture_);
}

void CameraInset::upload(const CameraImage& img) {
  const Image picture = channel_ == Channel::rgb ? img.rgb : channel_ == Channel::depth ? depth_as_grey(img) : segmentation_as_colours(img);
  if (texture_ == 0) {
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  // Top row first: ImGui's uv (0, 0) is the image's top left, which is the texture's first row.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, picture.width, picture.height, 0, GL_RGB, GL_UNSIGNED_BYTE, picture.rgb.data());
  glBindTexture(GL_TEXTURE_2D, 0);
  uploaded_camera_ = camera_;
  uploaded_samples_ = img.samples;
  uploaded_channel_ = channel_;
}

void CameraInset::draw(std::size_t drone) {
  placement_ = {};
  const std::vector<CameraImage>& images = cameras_->images();
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < images.size(); ++k) {
    if (images[k].drone == drone) mine.push_back(k);
  }
  if (mine.empty() || !shown) return;
  if (std::find(mine.begin(), mine.end(), camera_) == mine.end()) camera_ = mine.front();
  const CameraImage& img = images[camera_];
  const SensorDesc& s = *img.desc;
  if (!has(s, channel_)) channel_ = s.rgb ? Channel::rgb : s.depth ? Channel::depth : Channel::segmentation;

  const float scale = std::min(kInsetPixels / static_cast<float>(s.width), 0.75f * kInsetPixels / static_cast<float>(s.height));
  const ImVec2 size(scale * static_cast<float>(s.width), scale * static_cast<float>(s.height));
  ImGui::SetNextWindowPos(ImVec2(10.0f, 70.0f), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowBgAlpha(0.85f);
  const std::string title = "camera " + img.label + "###camera inset";
  if (!ImGui::Begin(title.c_str(), &shown, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoFocusOnAppearing)) {
    ImGui::End();
    return;
  }
  if (mine.size() > 1) {
    for (std::size_t k : mine) {
      if (ImGui::RadioButton(images[k].desc->name.c_str(), camera_ == k)) camera_ = k;
      ImGui::SameLine();
    }
    ImGui::NewLine();
  }
  const struct {
    Channel c;
    const char* label;
  } channels[] = {{Channel::rgb, "RGB"}, {Channel::depth, "depth"}, {Channel::segmentation, "segmentation"}};
  for (const auto& c : channels) {
    if (!has(s, c.c)) continue;
    if (ImGui::RadioButton(c.label, channel_ == c.c)) channel_ = c.c;
    ImGui::SameLine();
  }
  ImGui::NewLine();
  if (img.samples == 0) {
    ImGui::Dummy(size);
    ImGui::TextDisabled("no frame yet");
    ImGui::End();
    return;
  }
  if (uploaded_camera_ != camera_ || uploaded_samples_ != img.samples || uploaded_channel_ != channel_) upload(img);
  const ImVec2 at = ImGui::GetCursorScreenPos();
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(texture_)), size);
  placement_ = {at.x, at.y, scale};
  if (ImGui::IsItemHovered() && channel_ != Channel::rgb) {
    // The value under the cursor: metres along the axis, or the id and what it stands for.
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int x = std::clamp(static_cast<int>((m.x - at.x) / scale), 0, s.width - 1);
    const int y = std::clamp(static_cast<int>((m.y - at.y) / scale), 0, s.height - 1);
    const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(s.width) + static_cast<std::size_t>(x);
    if (channel_ == Channel::depth) {
      if (std::isinf(img.depth[k])) ImGui::SetTooltip("(%d, %d): nothing within %.0f m", x, y, s.far);
      else ImGui::SetTooltip("(%d, %d): %.3f m", x, y, static_cast<double>(img.depth[k]));
    } else {
      const auto id = static_cast<std::size_t>(img.segmentation[k]);
      if (id < ids_.size()) ImGui::SetTooltip("(%d, %d): id %zu, %s '%s'", x, y, id, ids_[id].type.c_str(), ids_[id].name.c_str());
      else ImGui::SetTooltip("(%d, %d): id %zu", x, y, id);
    }
  }
  ImGui::Text("%dx%d at %.0f Hz, frame %ld, t = %.2f s", s.width, s.height, s.rate_hz, img.samples - 1, img.t);
  ImGui::End();
}

}  // namespace dronesim
