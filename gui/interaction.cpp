#include "gui/interaction.hpp"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "config/yaml_map.hpp"
#include "engine/tunable.hpp"

namespace dronesim {
namespace {

using nlohmann::json;

json vec_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

const char* kind_name(InputEvent::Kind k) {
  switch (k) {
    case InputEvent::Kind::click:
      return "click";
    case InputEvent::Kind::drag:
      return "drag";
    case InputEvent::Kind::wheel:
      return "wheel";
    case InputEvent::Kind::key:
      return "key";
    case InputEvent::Kind::set:
      return "set";
    case InputEvent::Kind::select:
      return "select";
    case InputEvent::Kind::push:
      return "push";
  }
  return "?";
}

constexpr int kRecordingVersion = 1;

}  // namespace

Interaction::Interaction(Session& session, int width, int height)
    : session_(&session), width_(width), height_(height), selected_(session.world().size(), 0) {
  if (!selected_.empty()) selected_[0] = 1;
  configs_.resize(session.world().size());
  commanded_.assign(session.world().size(), 0);
  for (const DroneDesc& d : session.scene().drones) {
    extent_ = std::max({extent_, d.init.p_W.head<2>().norm(), d.target.head<2>().norm(), d.init.p_W.z(), d.target.z()});
  }
  refresh();
}

Interaction::~Interaction() {
  if (refused_ > kShownRefusals) {
    std::fprintf(stderr, "dronesim: %ld more scripted inputs refused (the first %ld are shown above)\n", refused_ - kShownRefusals,
                 kShownRefusals);
  }
}

std::vector<std::size_t> Interaction::selection() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < selected_.size(); ++i) {
    if (selected_[i]) out.push_back(i);
  }
  return out;
}

void Interaction::set_viewport(int width, int height) {
  width_ = std::max(1, width);
  height_ = std::max(1, height);
}

Camera Interaction::camera() const {
  // The scene camera may follow a drone, so it needs the drones' poses: a snapshot, only then.
  return user_camera_ ? camera(Snapshot{}) : camera(take_snapshot(session_->world()));
}

Camera Interaction::camera(const Snapshot& snapshot) const {
  const World& w = session_->world();
  if (!user_camera_) return Camera::from_scene(session_->scene().camera, snapshot, session_->scene(), width_, height_);
  Eigen::Vector3d target = look_at_;
  if (follow_) {
    const std::vector<std::size_t> sel = selection();
    if (!sel.empty()) {
      target.setZero();
      for (std::size_t i : sel) target += w.drone(i).quad->position();
      target /= static_cast<double>(sel.size());
    }
  }
  // Over a ground the eye stays above it, whatever the orbit and the followed drone's height.
  double pitch = pitch_;
  if (w.scene().world.ground) {
    pitch = std::max(pitch, std::asin(std::clamp((kMinEyeHeight - target.z()) / distance_, -1.0, 1.0)));
  }
  const Eigen::Vector3d dir(std::cos(pitch) * std::cos(yaw_), std::cos(pitch) * std::sin(yaw_), std::sin(pitch));
  return Camera(target + distance_ * dir, target, session_->scene().camera.fov_deg, width_, height_);
}

void Interaction::user_camera() {
  if (user_camera_) return;
  const Camera c = camera();
  const Eigen::Vector3d d = c.eye() - c.target();
  look_at_ = c.target();
  distance_ = std::max(kMinDistance, d.norm());
  yaw_ = std::atan2(d.y(), d.x());
  pitch_ = std::asin(std::clamp(d.z() / distance_, -1.0, 1.0));
  user_camera_ = true;
}

void Interaction::drag(const InputEvent& e) {
  user_camera();
  const bool ground = session_->scene().world.ground;
  if (e.button == 1) {
    yaw_ -= kOrbitRadPerPixel * e.delta.x();
    // Over a ground, no lower than level (the eye stays above it: see camera()).
    pitch_ = std::clamp(pitch_ + kOrbitRadPerPixel * e.delta.y(), ground ? 0.0 : -kMaxPitch, kMaxPitch);
    return;
  }
  // Pan in the view plane, so that the point under the cursor stays under it at the look-at depth.
  const Camera c = camera();
  const Eigen::Vector3d f = (c.target() - c.eye()).normalized();
  const Eigen::Vector3d right = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(f);
  const double metres_per_pixel = 2.0 * distance_ * std::tan(c.fov_deg() * M_PI / 360.0) / height_;
  if (follow_) follow_ = false;
  look_at_ = c.target() + metres_per_pixel * (-e.delta.x() * right + e.delta.y() * up);
  clamp_look_at();
}

void Interaction::clamp_look_at() {
  // The look-at point stays on or above the ground and within a few extents of the scene, so a
  // pan or a zoom cannot lose the view in the fog or under the floor.
  if (session_->scene().world.ground) look_at_.z() = std::max(look_at_.z(), 0.0);
  const double reach = 4.0 * extent_;
  if (look_at_.head<2>().norm() > reach) look_at_.head<2>() *= reach / look_at_.head<2>().norm();
}

void Interaction::centre_on_selection() {
  const std::vector<std::size_t> sel = selection();
  if (sel.empty()) return;
  user_camera();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i : sel) c += session_->world().drone(i).quad->position();
  look_at_ = c / static_cast<double>(sel.size());
  follow_ = false;
  clamp_look_at();
}

void Interaction::reset_view() {
  user_camera_ = false;
  follow_ = false;
}

void Interaction::wheel(const InputEvent& e) {
  user_camera();
  const Camera before = camera();
  const double d0 = distance_;
  distance_ = std::clamp(distance_ * std::pow(kZoomPerNotch, e.wheel), kMinDistance, 20.0 * extent_);
  if (!e.at_cursor || follow_ || e.pixel.x() < 0 || e.pixel.y() < 0 || e.pixel.x() >= width_ || e.pixel.y() >= height_) return;
  // Towards the cursor: the point under it, on the plane through the look-at point facing the
  // eye, stays under it. The eye moves to the look-at point by d1/d0, so (similar triangles)
  // the look-at point moves to that point by the same factor.
  const Ray ray = before.ray(e.pixel.x(), e.pixel.y());
  const Eigen::Vector3d f = (before.target() - before.eye()).normalized();
  const double along = ray.dir.dot(f);
  if (along <= 1e-6) return;
  const Eigen::Vector3d under = ray.origin + ((before.target() - ray.origin).dot(f) / along) * ray.dir;
  look_at_ = under + (distance_ / d0) * (before.target() - under);
  clamp_look_at();
}

std::string Interaction::handle(InputEvent e) {
  refresh();
  e.tick = session_->ticks();
  std::string why;
  switch (e.kind) {
    case InputEvent::Kind::click:
      if (!e.camera) {
        const Camera c = camera();
        e.camera = CameraPose{c.eye(), c.target(), c.fov_deg(), c.width(), c.height()};
      }
      why = click(e);
      clicked_ = true;
      break;
    case InputEvent::Kind::drag:
      drag(e);
      return {};
    case InputEvent::Kind::wheel:
      wheel(e);
      return {};
    case InputEvent::Kind::key:
      if (e.key == "p") {
        // A push of the selected drones: recorded as the pushes it makes.
        for (std::size_t i : selection()) {
          const double m = session_->world().drone(i).desc->model->mass;
          InputEvent p;
          p.kind = InputEvent::Kind::push;
          p.drone = session_->world().drone(i).desc->name;
          p.duration = push_duration;
          p.force = m * push_delta_v / push_duration;
          handle(p);
        }
        return {};
      }
      why = key(e.key);
      break;
    case InputEvent::Kind::set:
      why = set(e);
      break;
    case InputEvent::Kind::select: {
      std::vector<char> sel(selected_.size(), 0);
      for (const std::string& n : e.names) {
        const int i = drone_index(n);
        if (i < 0) {
          why = "no drone named '" + n + "'";
          break;
        }
        sel[static_cast<std::size_t>(i)] = 1;
      }
      if (why.empty()) selected_ = sel;
      break;
    }
    case InputEvent::Kind::push: {
      const int i = drone_index(e.drone);
      if (i < 0) why = "no drone named '" + e.drone + "'";
      else if (!e.force.allFinite() || !(e.duration > 0.0 && std::isfinite(e.duration)))
        why = "push: force and duration must be finite, duration positive";
      else session_->submit(cmd::Push{static_cast<std::size_t>(i), e.force, e.duration});
      break;
    }
  }
  if (why.empty()) {
    ++submitted_;
    record(e);
  }
  last_error_ = why;
  return why;
}

std::string Interaction::click(const InputEvent& e) {
  const CameraPose& pose = *e.camera;
  if (e.pixel.x() < 0 || e.pixel.y() < 0 || e.pixel.x() >= pose.width || e.pixel.y() >= pose.height) {
    return "click outside the view";
  }
  const Camera cam(pose.eye, pose.target, pose.fov_deg, pose.width, pose.height);
  const Ray ray = cam.ray(e.pixel.x(), e.pixel.y());
  // A click on a drone selects it.
  if (const std::optional<std::size_t> hit = pick(cam, e.pixel)) {
    if (!e.shift) std::fill(selected_.begin(), selected_.end(), 0);
    selected_[*hit] = e.shift ? !selected_[*hit] : 1;
    return {};
  }
  const World& w = session_->world();

  const std::vector<std::size_t> sel = selection();
  if (sel.empty()) return "no drone selected";
  // Targets and queues as they will be once the commands already queued have landed.
  const auto last_point = [&](std::size_t i) { return e.shift ? plan_[i].back() : plan_[i].front(); };
  const Eigen::Vector3d base = last_point(sel.front());
  std::optional<Eigen::Vector3d> p = intersect_horizontal(ray, ground_picking_ ? 0.0 : base.z());
  // An obstacle under the cursor (met before the ground) takes the click: the target goes onto
  // its surface, lifted clear of it by the drone's size (a target on top of a box is one click).
  std::string obstacle;
  const std::optional<Eigen::Vector3d> ground = intersect_horizontal(ray, 0.0);
  const double reach = ground ? (*ground - ray.origin).norm() : 1e4;
  if (const std::optional<RayHit> hit = w.ray_cast(ray.origin, ray.origin + reach * ray.dir); hit && is_obstacle_index(hit->user_index)) {
    const double lift = w.drone(sel.front()).quad->model().collision_half_extents.maxCoeff() + 0.1;
    const Eigen::Vector3d n = hit->normal.dot(ray.dir) < 0.0 ? hit->normal : Eigen::Vector3d(-hit->normal);
    p = hit->point + lift * n;
    obstacle = w.obstacles()[obstacle_of_index(hit->user_index)].name;
  }
  if (!p) return "the click does not meet the " + std::string(ground_picking_ ? "ground" : "target plane");
  if (ground_picking_ && obstacle.empty()) p->z() = base.z();
  const Eigen::Vector3d offset = *p - base;
  std::string ended;  // the drones whose trajectory this click ends
  for (std::size_t i : sel) {
    const Eigen::Vector3d to = last_point(i) + offset;
    commanded_[i] = 1;
    if (!e.shift && w.drone(i).trajectory) ended += (ended.empty() ? "" : ", ") + w.drone(i).desc->name;
    if (e.shift) {
      session_->submit(cmd::AppendWaypoint{i, to});
      plan_[i].push_back(to);
    } else {
      session_->submit(cmd::SetTarget{i, to, std::nullopt});
      plan_[i].assign(1, to);
    }
  }
  if (!ended.empty()) set_note("the click ended the trajectory of " + ended + ": it holds the clicked target");
  else if (!obstacle.empty()) set_note("target on obstacle '" + obstacle + "'");
  return {};
}

std::optional<std::size_t> Interaction::pick(const Camera& camera, const Eigen::Vector2d& pixel) const {
  const Ray ray = camera.ray(pixel.x(), pixel.y());
  const World& w = session_->world();
  // The nearest drone whose centre is within reach of the ray.
  std::optional<std::size_t> hit;
  double nearest = 1e300;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const Eigen::Vector3d d = w.drone(i).quad->position() - ray.origin;
    const double along = d.dot(ray.dir);
    const double reach = std::max(0.12, 1.2 * w.drone(i).quad->model().arm_length());
    if (along > 0.0 && (d - along * ray.dir).norm() < reach && along < nearest) {
      nearest = along;
      hit = i;
    }
  }
  return hit;
}

void Interaction::set_note(std::string text) {
  note_ = std::move(text);
  note_time_ = session_->wall_seconds();
}

std::string Interaction::key(const std::string& name) {
  if (name == "space") {
    paused_ = !paused_;
    session_->submit(cmd::Pause{paused_});
  } else if (name == "period") {
    session_->submit(cmd::SingleStep{});
  } else if (name == "r") {
    session_->submit(cmd::Reset{});
  } else if (name == "f") {
    user_camera();
    follow_ = !follow_;
  } else if (name == "v") {
    reset_view();
  } else if (name == "c") {
    centre_on_selection();
  } else if (name == "f1") {
    help_ = !help_;
  } else if (name == "g") {
    ground_picking_ = !ground_picking_;
  } else if (name == "a") {
    std::fill(selected_.begin(), selected_.end(), 1);
  } else if (name == "tab") {
    const std::vector<std::size_t> sel = selection();
    const std::size_t next = sel.empty() ? 0 : (sel.back() + 1) % selected_.size();
    std::fill(selected_.begin(), selected_.end(), 0);
    if (!selected_.empty()) selected_[next] = 1;
  } else {
    return "unknown key '" + name + "'";
  }
  return {};
}

std::string Interaction::set(const InputEvent& e) {
  const FieldSpec* spec = find_field(e.field);
  if (!spec) return "unknown field '" + e.field + "'";
  if (const std::string why = check_value(*spec, e.value); !why.empty()) return e.field + ": " + why;
  if (spec->scope == FieldSpec::Scope::world) {
    WindDesc wind = wind_;
    if (const std::string why = apply_world_field(wind, e.field, e.value); !why.empty()) return e.field + ": " + why;
    wind_ = wind;
    wind_set_ = true;
    session_->submit(cmd::SetWind{wind});
    return {};
  }
  const int i = drone_index(e.drone);
  if (i < 0) return "no drone named '" + e.drone + "'";
  const auto d = static_cast<std::size_t>(i);
  if (spec->scope == FieldSpec::Scope::drone) {
    commanded_[d] = 1;
    if (e.field == "target") {
      const Eigen::Vector3d p(e.value.numbers[0], e.value.numbers[1], e.value.numbers[2]);
      session_->submit(cmd::SetTarget{d, p, std::nullopt});
      plan_[d].assign(1, p);
    } else {
      session_->submit(cmd::SetTarget{d, plan_[d].front(), e.value.numbers[0]});
      plan_[d].resize(1);
    }
    return {};
  }
  ctrl::ControllerConfig c = configs_[d];
  if (const std::string why = apply_controller_field(c, e.field, e.value); !why.empty()) return e.field + ": " + why;
  configs_[d] = c;
  session_->submit(cmd::SetController{d, c});
  return {};
}

void Interaction::add_script(std::vector<InputEvent> events) {
  script_.insert(script_.end(), events.begin(), events.end());
  std::stable_sort(script_.begin() + static_cast<long>(next_script_), script_.end(),
                   [](const InputEvent& a, const InputEvent& b) { return a.tick < b.tick; });
}

void Interaction::refresh() {
  if (!stale_) return;
  stale_ = false;
  const World& w = session_->world();
  plan_.resize(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) {
    const DroneRuntime& d = w.drone(i);
    configs_[i] = d.controller->config();
    plan_[i].assign(1, d.setpoint.p_W);
    plan_[i].insert(plan_[i].end(), d.waypoints.begin(), d.waypoints.end());
  }
  wind_ = w.wind_desc();
  paused_ = session_->paused();
}

void Interaction::before_tick(Session& session) {
  // What this layer asked for before the last boundary has landed (or been refused) by now: the
  // world is read again when next needed (not every tick: that would copy every drone's plan).
  // Commands still queued for this boundary keep the plan that includes them.
  if (submitted_ == 0) stale_ = true;
  submitted_ = 0;
  notice_scripted_events(session);
  while (next_script_ < script_.size() && script_[next_script_].tick <= session.ticks()) {
    InputEvent e = script_[next_script_++];
    std::unique_ptr<std::ofstream> keep;
    keep.swap(recording_);  // scripted input is the scene's, not the person's: not recorded
    const std::string why = handle(e);
    keep.swap(recording_);
    if (why.empty()) continue;
    // The first few refusals each get their line; the rest are counted (a script of 1e5 bad
    // clicks printed 1e5 lines), and the count is given when the interaction ends.
    if (++refused_ <= kShownRefusals) {
      std::fprintf(stderr, "dronesim: t = %.3f s: scripted %s refused: %s\n", session.world().time(), kind_name(e.kind), why.c_str());
    }
  }
}

void Interaction::notice_scripted_events(Session& session) {
  // A scene's scripted target, trajectory or wind that lands on what the person set replaces it:
  // say so, rather than have a click seem ignored.
  const World& w = session.world();
  const std::vector<EventDesc>& events = session.scene().events;
  if (w.events_fired() < events_seen_) events_seen_ = 0;  // a reset: the script starts again
  std::string replaced;
  bool wind = false;
  for (; events_seen_ < w.events_fired(); ++events_seen_) {
    const EventDesc& ev = events[events_seen_];
    if (ev.kind == EventDesc::Kind::wind) {
      wind |= wind_set_;
    } else if ((ev.kind == EventDesc::Kind::target || ev.kind == EventDesc::Kind::trajectory) && ev.drone >= 0 &&
               commanded_[static_cast<std::size_t>(ev.drone)]) {
      const std::string& name = w.drone(static_cast<std::size_t>(ev.drone)).desc->name;
      if (replaced.find(name) == std::string::npos) replaced += (replaced.empty() ? "" : ", ") + name;
      commanded_[static_cast<std::size_t>(ev.drone)] = 0;
    }
  }
  if (!replaced.empty()) set_note("the scene's script replaced the target you set for " + replaced);
  else if (wind) set_note("the scene's script changed the wind you set");
  if (wind) wind_set_ = false;
}

void Interaction::record_to(const std::string& path) {
  recording_ = std::make_unique<std::ofstream>(path, std::ios::trunc);
  if (!*recording_) throw std::runtime_error("cannot write the recording " + path);
  *recording_ << json{{"dronesim_recording", kRecordingVersion}, {"scene", session_->scene().name}, {"seed", session_->seed()}}.dump()
              << "\n";
}

void Interaction::close_recording() {
  if (!recording_) return;
  *recording_ << json{{"tick", session_->ticks()}, {"kind", "end"}}.dump() << "\n";
  recording_->close();
  recording_.reset();
}

void Interaction::record(const InputEvent& e) {
  if (!recording_ || e.kind == InputEvent::Kind::drag || e.kind == InputEvent::Kind::wheel) return;
  json j{{"tick", e.tick}, {"kind", kind_name(e.kind)}};
  switch (e.kind) {
    case InputEvent::Kind::click:
      j["pixel"] = vec_json(e.pixel);
      j["shift"] = e.shift;
      j["camera"] = {{"eye", vec_json(e.camera->eye)},
                     {"target", vec_json(e.camera->target)},
                     {"fov_deg", e.camera->fov_deg},
                     {"width", e.camera->width},
                     {"height", e.camera->height}};
      break;
    case InputEvent::Kind::key:
      j["key"] = e.key;
      break;
    case InputEvent::Kind::set:
      j["drone"] = e.drone;
      j["field"] = e.field;
      j["value"] = e.value.text.empty() ? json(e.value.numbers) : json(e.value.text);
      break;
    case InputEvent::Kind::select:
      j["names"] = e.names;
      break;
    case InputEvent::Kind::push:
      j["drone"] = e.drone;
      j["force"] = vec_json(e.force);
      j["duration"] = e.duration;
      break;
    default:
      break;
  }
  *recording_ << j.dump() << "\n";
  recording_->flush();
}

std::vector<InputEvent> read_recording(const std::string& path, long& end_tick, const std::string& scene_name) {
  check_input_file(path, kMaxRecordingBytes);
  std::ifstream in(path);
  if (!in) throw InputError(path, 1, 1, "file", "cannot read the recording");
  std::vector<InputEvent> events;
  std::string line;
  int n = 0;
  end_tick = -1;
  bool header = false;
  // Line by line, each bounded: a recording's lines are short, and a whole 100 MB line parsed
  // as JSON took 2.9 GB.
  constexpr std::size_t kMaxLine = 64 * 1024;
  const auto next_line = [&]() {
    line.clear();
    int c = 0;
    while ((c = in.get()) != std::char_traits<char>::eof() && c != '\n') {
      if (line.size() == kMaxLine) throw InputError(path, n + 1, 1, "line", "longer than 64 KiB: not a recording's line");
      line.push_back(static_cast<char>(c));
    }
    return c != std::char_traits<char>::eof() || !line.empty();
  };
  while (next_line()) {
    ++n;
    if (line.empty()) continue;
    const auto fail = [&](const std::string& field, const std::string& what) { throw InputError(path, n, 1, field, what); };
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      fail("json", e.what());
    }
    if (!header) {
      if (!j.contains("dronesim_recording")) fail("dronesim_recording", "not a dronesim recording (no header line)");
      if (j["dronesim_recording"] != kRecordingVersion) fail("dronesim_recording", "unknown version");
      // Made on another scene, its clicks and ticks mean something else.
      if (!scene_name.empty() && j.contains("scene") && j["scene"].is_string() && j["scene"].get<std::string>() != scene_name) {
        fail("scene", "recorded on scene '" + j["scene"].get<std::string>() + "', not '" + scene_name + "'");
      }
      header = true;
      continue;
    }
    if (end_tick >= 0) fail("end", "events after the end line");
    try {
      InputEvent e;
      // Session ticks only move forward: a negative or earlier tick is not a recording's. Read
      // as the number it is (a cast of 1e300 or 2^64 - 1 to long is no tick at all).
      const json& tick = j.at("tick");
      if (!tick.is_number()) fail("tick", "expected a whole number of physics ticks");
      const double value = tick.is_number_unsigned()  ? static_cast<double>(tick.get<std::uint64_t>())
                           : tick.is_number_integer() ? static_cast<double>(tick.get<std::int64_t>())
                                                      : tick.get<double>();
      if (!(value >= 0.0)) fail("tick", "negative");
      if (value != std::floor(value)) fail("tick", "not a whole number of physics ticks");
      if (value > kMaxTicks) fail("tick", "past the limit of 1e12 physics ticks");
      e.tick = static_cast<long>(value);
      if (!events.empty() && e.tick < events.back().tick) fail("tick", "earlier than the event before it (ticks must not go backwards)");
      const std::string kind = j.at("kind").get<std::string>();
      const auto vec = [&](const char* key, int size) {
        const std::vector<double> v = j.at(key).get<std::vector<double>>();
        if (static_cast<int>(v.size()) != size) fail(key, "expected " + std::to_string(size) + " numbers");
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), size));
      };
      if (kind == "end") {
        end_tick = e.tick;
        continue;
      }
      if (kind == "click") {
        e.kind = InputEvent::Kind::click;
        e.pixel = vec("pixel", 2);
        e.shift = j.at("shift").get<bool>();
        const json& c = j.at("camera");
        CameraPose pose;
        const std::vector<double> eye = c.at("eye").get<std::vector<double>>(), target = c.at("target").get<std::vector<double>>();
        if (eye.size() != 3 || target.size() != 3) fail("camera", "eye and target need 3 numbers");
        pose.eye = Eigen::Vector3d(eye[0], eye[1], eye[2]);
        pose.target = Eigen::Vector3d(target[0], target[1], target[2]);
        pose.fov_deg = c.at("fov_deg").get<double>();
        pose.width = c.at("width").get<int>();
        pose.height = c.at("height").get<int>();
        e.camera = pose;
      } else if (kind == "key") {
        e.kind = InputEvent::Kind::key;
        e.key = j.at("key").get<std::string>();
      } else if (kind == "set") {
        e.kind = InputEvent::Kind::set;
        e.drone = j.at("drone").get<std::string>();
        e.field = j.at("field").get<std::string>();
        if (j.at("value").is_string()) e.value.text = j["value"].get<std::string>();
        else e.value.numbers = j["value"].get<std::vector<double>>();
      } else if (kind == "select") {
        e.kind = InputEvent::Kind::select;
        e.names = j.at("names").get<std::vector<std::string>>();
      } else if (kind == "push") {
        e.kind = InputEvent::Kind::push;
        e.drone = j.at("drone").get<std::string>();
        e.force = vec("force", 3);
        e.duration = j.at("duration").get<double>();
      } else {
        fail("kind", "unknown event kind '" + kind + "'");
      }
      events.push_back(std::move(e));
    } catch (const json::exception& e) {
      fail("event", e.what());
    }
  }
  if (!header) throw InputError(path, 1, 1, "dronesim_recording", "empty recording");
  if (end_tick < 0) throw InputError(path, n, 1, "end", "the recording has no end line (was the window closed cleanly?)");
  return events;
}

}  // namespace dronesim
