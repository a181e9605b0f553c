#include "render/onboard.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "engine/telemetry.hpp"

namespace dronesim {
namespace fs = std::filesystem;

namespace {

constexpr int kOnboardShadowSize = 1024;  ///< shadow map of a camera that asks for shadows

bool saves(const SensorDesc& s, const OnboardCameras::Options& o) { return !o.out_dir.empty() && (s.save || o.save_all); }

}  // namespace

Camera onboard_camera(const SensorDesc& s, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WB) {
  const Eigen::Matrix3d R_WS = q_WB.toRotationMatrix() * s.q_BS.toRotationMatrix();
  const Eigen::Vector3d eye = p_W + q_WB * s.position;
  return Camera(eye, eye + R_WS.col(0), R_WS.col(2), s.fov_deg, s.width, s.height, s.near, s.far);
}

std::vector<SegmentationId> segmentation_ids(const Scene& scene) {
  std::vector<SegmentationId> out(2 + scene.obstacles.size() + scene.drones.size());
  out[0] = {"sky", "sky"};
  out[1] = {"ground", "ground"};
  for (std::size_t k = 0; k < scene.obstacles.size(); ++k)
    out.at(static_cast<std::size_t>(scene.obstacle_id(k))) = {"obstacle", scene.obstacles[k].name};
  for (std::size_t i = 0; i < scene.drones.size(); ++i)
    out.at(static_cast<std::size_t>(scene.drone_id(i))) = {"drone", scene.drones[i].name};
  return out;
}

bool OnboardCameras::needed(const Scene& scene) {
  for (const DroneDesc& d : scene.drones) {
    for (const SensorDesc& s : d.sensors) {
      if (s.type == SensorDesc::Type::camera) return true;
    }
  }
  return false;
}

OnboardCameras::OnboardCameras(const Scene& scene, const Options& options, bool own_context) : options_(options) {
  if (own_context) gl_ = std::make_unique<HeadlessGl>();
  bool any_saved = false;
  for (std::size_t i = 0; i < scene.drones.size(); ++i) {
    for (const SensorDesc& s : scene.drones[i].sensors) {
      if (s.type != SensorDesc::Type::camera) continue;
      CameraImage img;
      img.desc = &s;
      img.drone = i;
      img.label = scene.drones[i].name + "." + s.name;
      images_.push_back(std::move(img));
      any_saved = any_saved || saves(s, options_);
    }
  }
  if (!any_saved) return;
  tmp_dir_ = options_.out_dir + "/cameras.tmp";
  fs::remove_all(tmp_dir_);
  fs::create_directories(tmp_dir_);
  // The id table, once per run.
  nlohmann::json ids;
  const std::vector<SegmentationId> table = segmentation_ids(scene);
  for (std::size_t id = 0; id < table.size(); ++id) ids[std::to_string(id)] = {{"type", table[id].type}, {"name", table[id].name}};
  write_file_atomically(tmp_dir_ + "/ids.json", ids.dump(2) + "\n");
  for (const CameraImage& img : images_) {
    if (saves(*img.desc, options_)) fs::create_directories(tmp_dir_ + "/" + img.label);
  }
}

OnboardCameras::~OnboardCameras() {
  if (!tmp_dir_.empty()) {
    std::error_code ec;
    fs::remove_all(tmp_dir_, ec);
  }
}

Renderer& OnboardCameras::renderer(int width, int height) {
  std::unique_ptr<Renderer>& r = renderers_[{width, height}];
  if (!r) r = std::make_unique<Renderer>(RenderOptions{width, height, kOnboardShadowSize}, default_mesh_dir());
  return *r;
}

void OnboardCameras::sample(const World& w) {
  std::optional<Snapshot> snap;  // taken once for every camera due now
  for (CameraImage& img : images_) {
    if (w.tick() < sample_tick(*img.desc, img.samples, w.scene().world.physics_hz) || !w.drone(img.drone).in_world) continue;
    if (!snap) snap = take_snapshot(w);
    capture(w, *snap, img);
    if (saves(*img.desc, options_)) save(img);
  }
}

void OnboardCameras::capture(const World& world, const Snapshot& snap, CameraImage& img) {
  const SensorDesc& s = *img.desc;
  const ctrl::State x = world.drone(img.drone).quad->state();
  const Camera cam = onboard_camera(s, x.p_W, x.q_WB);
  Renderer& r = renderer(s.width, s.height);
  CameraDesc look;
  look.shadows = s.shadows;
  look.targets = look.trails = look.wind_arrow = false;
  RenderListOptions o{s.height, kOnboardShadowSize, static_cast<int>(img.drone), false, false};
  img.t = world.time();
  ++img.samples;
  render_views(r, snap, cam, look, o, ViewChannels{s.rgb, s.depth, s.segmentation}, img);
}

void render_views(Renderer& r, const Snapshot& snap, const Camera& cam, const CameraDesc& look, RenderListOptions o, const ViewChannels& c,
                  CameraImage& img) {
  if (c.rgb || c.depth) {
    o.segmentation = false;
    r.draw(build_render_list(snap, cam, look, o));
    if (c.rgb) img.rgb = r.read_back();
    if (c.depth) {
      // Window depth d in [0, 1] back to eye depth: z_ndc = 2 d - 1, z = 2 n f / (f + n - z_ndc (f - n)).
      const std::vector<float> d = r.read_depth();
      const double n = cam.near(), f = cam.far();
      img.depth.resize(d.size());
      for (std::size_t k = 0; k < d.size(); ++k) {
        const double z_ndc = 2.0 * d[k] - 1.0;
        img.depth[k] = d[k] >= 1.0f ? std::numeric_limits<float>::infinity() : static_cast<float>(2.0 * n * f / (f + n - z_ndc * (f - n)));
      }
    }
  }
  if (c.segmentation) {
    o.segmentation = true;
    r.draw(build_render_list(snap, cam, look, o));
    const Image ids = r.read_back();
    img.segmentation.resize(static_cast<std::size_t>(ids.width) * static_cast<std::size_t>(ids.height));
    for (std::size_t k = 0; k < img.segmentation.size(); ++k) {
      const std::uint8_t* p = &ids.rgb[3 * k];
      img.segmentation[k] = p[0] | (p[1] << 8) | (p[2] << 16);
    }
  }
}

Image depth_as_grey(const CameraImage& img) {
  if (img.depth.empty()) return {};
  Image out(img.desc->width, img.desc->height);
  for (std::size_t k = 0; k < img.depth.size(); ++k) {
    const float d = img.depth[k];
    std::fill_n(&out.rgb[3 * k], 3, static_cast<std::uint8_t>(std::isinf(d) ? 0 : std::clamp(255.0 - 20.0 * d, 40.0, 255.0)));
  }
  return out;
}

Image segmentation_as_colours(const CameraImage& img) {
  if (img.segmentation.empty()) return {};
  static constexpr std::uint8_t kPalette[8][3] = {{0, 0, 0},     {90, 160, 90},  {230, 160, 40}, {60, 120, 230},
                                                  {220, 60, 60}, {160, 80, 200}, {240, 240, 80}, {80, 220, 220}};
  Image out(img.desc->width, img.desc->height);
  for (std::size_t k = 0; k < img.segmentation.size(); ++k) std::copy_n(kPalette[img.segmentation[k] % 8], 3, &out.rgb[3 * k]);
  return out;
}

void OnboardCameras::save(const CameraImage& img) const {
  char index[24];
  std::snprintf(index, sizeof index, "%06ld", img.samples - 1);
  const std::string base = tmp_dir_ + "/" + img.label + "/";
  const SensorDesc& s = *img.desc;
  if (s.rgb) write_png(base + "rgb_" + index + ".png", img.rgb);
  if (s.depth) {
    std::vector<std::uint16_t> mm(img.depth.size());
    for (std::size_t k = 0; k < mm.size(); ++k) {
      const double v = std::round(1000.0 * static_cast<double>(img.depth[k]));
      mm[k] = std::isfinite(img.depth[k]) ? static_cast<std::uint16_t>(std::clamp(v, 1.0, 65535.0)) : 0;
    }
    write_png16(base + "depth_" + index + ".png", s.width, s.height, mm);
  }
  if (s.segmentation) {
    std::vector<std::uint16_t> ids(img.segmentation.size());
    for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<std::uint16_t>(std::min(img.segmentation[k], 65535));
    write_png16(base + "seg_" + index + ".png", s.width, s.height, ids);
  }
}

void OnboardCameras::restart(const World&) {
  for (CameraImage& img : images_) {
    img.t = -1.0;
    img.samples = 0;
  }
  if (tmp_dir_.empty()) return;
  for (const CameraImage& img : images_) {
    if (!saves(*img.desc, options_)) continue;
    fs::remove_all(tmp_dir_ + "/" + img.label);
    fs::create_directories(tmp_dir_ + "/" + img.label);
  }
}

void OnboardCameras::commit() {
  if (tmp_dir_.empty()) return;
  const std::string path = options_.out_dir + "/cameras";
  fs::remove_all(path);
  fs::rename(tmp_dir_, path);
  tmp_dir_.clear();
}

}  // namespace dronesim
