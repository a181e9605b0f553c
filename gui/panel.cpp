#include "gui/panel.hpp"

#include "gui/camera_inset.hpp"
#include "gui/polyline.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "controllers/analysis.hpp"
#include "engine/tunable.hpp"

namespace dronesim {
namespace {

constexpr double kPlotSeconds = 10.0;
const ImVec4 kRed(1.0f, 0.35f, 0.3f, 1.0f);
const ImVec4 kYellow(1.0f, 0.85f, 0.3f, 1.0f);
const ImU32 kAxisColours[3] = {IM_COL32(230, 80, 70, 255), IM_COL32(90, 190, 90, 255), IM_COL32(90, 140, 240, 255)};

std::string format_value(const FieldValue& v) {
  if (!v.text.empty()) return v.text;
  std::string out;
  for (double x : v.numbers) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    out += (out.empty() ? "" : ", ") + std::string(buf);
  }
  return out;
}

/// Numbers separated by commas or spaces; "" and the reason when a token is not a number.
std::string parse_numbers(const std::string& text, std::vector<double>& out) {
  std::string s = text;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  std::string token;
  while (in >> token) {
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') return "'" + token + "' is not a number";
    out.push_back(v);
  }
  return {};
}

FieldValue numbers(std::initializer_list<double> v) { return {std::vector<double>(v), {}}; }

FieldValue vec(const Eigen::VectorXd& v) { return {std::vector<double>(v.data(), v.data() + v.size()), {}}; }

constexpr float kPlotLineWidth = 2.0f;   ///< pixels
constexpr float kPlotsBgAlpha = 0.8f;    ///< the plots window's background over the view
constexpr float kPlotTolerance = 0.25f;  ///< pixels: a trace's points this close to the line drawn are left out

/// The points of a trace as drawn: samples that fall in one pixel column become that column's
/// extremes in time order (one point where they span under a pixel), so a smooth trace costs a
/// point a column however many samples it holds, and a spike inside a column still shows.
template <class XFn, class YFn>
std::vector<ImVec2> column_extremes(const std::deque<float>& v, XFn X, YFn Y, const std::deque<float>& t) {
  std::vector<ImVec2> pts;
  pts.reserve(std::min<std::size_t>(v.size(), 1024));
  std::size_t k = 0;
  while (k < v.size()) {
    const float column = std::floor(X(t[k]));
    // The column's topmost and bottommost points (screen y grows downwards), and its last.
    ImVec2 top(X(t[k]), Y(v[k])), bottom = top, last = top;
    std::size_t top_k = k, bottom_k = k;
    for (++k; k < v.size() && std::floor(X(t[k])) == column; ++k) {
      last = ImVec2(X(t[k]), Y(v[k]));
      if (last.y < top.y) top = last, top_k = k;
      if (last.y > bottom.y) bottom = last, bottom_k = k;
    }
    if (bottom.y - top.y < 1.0f) {
      pts.push_back(last);
    } else {
      pts.push_back(top_k < bottom_k ? top : bottom);
      pts.push_back(top_k < bottom_k ? bottom : top);
    }
  }
  return pts;
}

/// A line plot of several series sharing one time axis, with an optional shaded band.
/// The vertical range spans at least `min_span` (so sub-millimetre noise is not blown up to
/// fill the plot); its two labels get as many digits as it takes to tell them apart. Returns its
/// rectangle (screen pixels).
std::pair<ImVec2, ImVec2> plot(const char* label, const std::deque<float>& t,
                               std::initializer_list<std::pair<const std::deque<float>*, ImU32>> series, float height, float min_span,
                               float band_lo = NAN, float band_hi = NAN) {
  const ImVec2 size(ImGui::GetContentRegionAvail().x, height);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(25, 28, 34, 255));
  ImGui::Dummy(size);
  // The title inside the plot, at its top right (the range's labels are at the left).
  const ImVec2 title = ImGui::CalcTextSize(label);
  dl->AddText(ImVec2(std::max(p0.x + 60.0f, p1.x - title.x - 4.0f), p0.y + 1), IM_COL32(150, 160, 175, 255), label);
  if (t.size() < 2) return {p0, p1};
  float lo = 1e30f, hi = -1e30f;
  for (const auto& [s, c] : series) {
    for (float v : *s) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (std::isfinite(band_lo)) lo = std::min(lo, band_lo), hi = std::max(hi, band_hi);
  if (hi - lo < min_span) {
    const float mid = 0.5f * (lo + hi);
    lo = mid - 0.5f * min_span;
    hi = mid + 0.5f * min_span;
  }
  const float pad = 0.08f * (hi - lo);
  lo -= pad;
  hi += pad;
  const float t1 = t.back(), t0 = t1 - static_cast<float>(kPlotSeconds);
  const auto X = [&](float tt) { return p0.x + (tt - t0) / (t1 - t0) * size.x; };
  const auto Y = [&](float v) { return p1.y - (v - lo) / (hi - lo) * size.y; };
  if (std::isfinite(band_lo)) {
    // Outside [band_lo, band_hi] is where the rotors cannot go: shaded.
    dl->AddRectFilled(ImVec2(p0.x, Y(hi)), ImVec2(p1.x, Y(band_hi)), IM_COL32(160, 60, 60, 70));
    dl->AddRectFilled(ImVec2(p0.x, Y(band_lo)), ImVec2(p1.x, Y(lo)), IM_COL32(160, 60, 60, 70));
  }
  for (const auto& [s, c] : series) {
    // An integer width: ImGui draws it with its baked line texture, two triangles a segment
    // (1.5 took six): llvmpipe pays per triangle, and the plots were most of the panel's cost.
    // The points within a quarter pixel of the line through their neighbours are left out.
    const std::vector<ImVec2> pts = simplify_polyline(column_extremes(*s, X, Y, t), kPlotTolerance);
    dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), c, 0, kPlotLineWidth);
  }
  char top[32], bottom[32];
  for (int digits = 3; digits <= 8; ++digits) {
    std::snprintf(top, sizeof top, "%.*g", digits, static_cast<double>(hi - pad));
    std::snprintf(bottom, sizeof bottom, "%.*g", digits, static_cast<double>(lo + pad));
    if (std::string(top) != bottom) break;
  }
  dl->AddText(ImVec2(p0.x + 3, p0.y + 1), IM_COL32(180, 180, 180, 255), top);
  dl->AddText(ImVec2(p0.x + 3, p1.y - 14), IM_COL32(180, 180, 180, 255), bottom);
  return {p0, p1};
}

/// The numbers that decide the poles, to know when to recompute them.
std::vector<double> poles_key(const ctrl::ControllerConfig& c) {
  std::vector<double> key{static_cast<double>(c.type), static_cast<double>(c.attitude)};
  for (const FieldSpec& f : field_specs()) {
    if (f.scope != FieldSpec::Scope::controller || f.type == FieldSpec::Type::choice) continue;
    const FieldValue v = controller_field(c, f.name);
    key.insert(key.end(), v.numbers.begin(), v.numbers.end());
  }
  return key;
}

}  // namespace

Panel::Panel(Interaction& input) : in_(&input) {}

void Panel::before_tick(Session& session) {
  if (session.world().tick() % session.log_every() == 0) sample();
}

std::array<float, 3> panel_backdrop() {
  // Under the panel the window was cleared to this before the panel's own background was drawn.
  constexpr float kUnder[3] = {0.1f, 0.1f, 0.12f};
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  const float c[3] = {bg.x, bg.y, bg.z};
  std::array<float, 3> out{};
  for (int i = 0; i < 3; ++i) out[i] = c[i] * bg.w + kUnder[i] * (1.0f - bg.w);
  return out;
}

float panel_width(int window_width) {
  const float w = static_cast<float>(window_width);
  return std::min(0.5f * w, std::clamp(0.32f * w, Panel::kMinWidth, Panel::kMaxWidth));
}

std::size_t Panel::focus() const {
  const std::vector<std::size_t> sel = in_->selection();
  return sel.empty() ? 0 : sel.front();
}

void Panel::sample() {
  const World& w = in_->session().world();
  if (w.size() == 0) return;
  const std::size_t f = focus();
  if (f != hist_drone_ || w.time() < hist_last_t_) {
    hist_ = History{};
    hist_drone_ = f;
  }
  if (w.time() == hist_last_t_) return;
  hist_last_t_ = w.time();
  const DroneRuntime& d = w.drone(f);
  const ctrl::State s = d.quad->state();
  const auto push = [](std::deque<float>& q, double v) { q.push_back(static_cast<float>(v)); };
  push(hist_.t, w.time());
  push(hist_.x, s.p_W.x());
  push(hist_.y, s.p_W.y());
  push(hist_.z, s.p_W.z());
  push(hist_.xr, d.setpoint.p_W.x());
  push(hist_.yr, d.setpoint.p_W.y());
  push(hist_.zr, d.setpoint.p_W.z());
  push(hist_.tilt, std::acos(std::clamp(s.q_WB.toRotationMatrix()(2, 2), -1.0, 1.0)) * 180.0 / M_PI);
  push(hist_.att_err, d.controller->diagnostics().attitude_error(s.q_WB) * 180.0 / M_PI);
  push(hist_.thrust, d.last_wrench.thrust);
  for (int r = 0; r < 4; ++r) push(hist_.w[r], d.quad->rotor_speeds()[r]);
  if (const SensorSystem* sensors = in_->session().sensors()) {
    for (const SensorReading& r : sensors->readings()) {
      if (r.drone != f || r.desc->type != SensorDesc::Type::imu) continue;
      for (int a = 0; a < 3; ++a) push(hist_.imu[a], r.accel[a]);
      break;
    }
  }
  while (!hist_.t.empty() && hist_.t.front() < w.time() - kPlotSeconds) {
    for (std::deque<float>* q : {&hist_.t, &hist_.x, &hist_.y, &hist_.z, &hist_.xr, &hist_.yr, &hist_.zr, &hist_.tilt, &hist_.att_err,
                                 &hist_.thrust, &hist_.w[0], &hist_.w[1], &hist_.w[2], &hist_.w[3]}) {
      q->pop_front();
    }
    for (std::deque<float>& q : hist_.imu) {
      if (!q.empty()) q.pop_front();
    }
  }
}

void Panel::set(const std::string& name, const FieldValue& value) {
  const FieldSpec* spec = find_field(name);
  std::string why;
  if (spec && spec->scope == FieldSpec::Scope::world) {
    InputEvent e;
    e.kind = InputEvent::Kind::set;
    e.field = name;
    e.value = value;
    why = in_->handle(e);
  } else {
    const World& w = in_->session().world();
    for (std::size_t i : in_->selection()) {
      InputEvent e;
      e.kind = InputEvent::Kind::set;
      e.drone = w.drone(i).desc->name;
      e.field = name;
      e.value = value;
      const std::string r = in_->handle(e);
      if (why.empty()) why = r;
    }
  }
  errors_[name] = why;
}

void Panel::key(const char* name) {
  InputEvent e;
  e.kind = InputEvent::Kind::key;
  e.key = name;
  in_->handle(e);
}

void Panel::field(const char* label, const std::string& name, const FieldValue& current, float lo, float hi, bool log) {
  ImGui::PushID(name.c_str());
  ImGui::TextUnformatted(label);
  const int n = static_cast<int>(current.numbers.size());
  std::vector<float> v(current.numbers.begin(), current.numbers.end());
  bool changed = false;
  const ImGuiSliderFlags flags = log ? ImGuiSliderFlags_Logarithmic : ImGuiSliderFlags_None;
  // Rows of up to four sliders; weights that come in threes (LQR's 12: p, v, rotation, w) in threes.
  const int per_row = n > 4 && n % 3 == 0 ? 3 : 4;
  for (int start = 0; start < n; start += per_row) {
    const int count = std::min(per_row, n - start);
    ImGui::PushID(start);
    ImGui::SetNextItemWidth(-1);
    if (count == 1) changed |= ImGui::SliderFloat("##s", &v[start], lo, hi, "%.4g", flags);
    else if (count == 2) changed |= ImGui::SliderFloat2("##s", &v[start], lo, hi, "%.4g", flags);
    else if (count == 3) changed |= ImGui::SliderFloat3("##s", &v[start], lo, hi, "%.4g", flags);
    else changed |= ImGui::SliderFloat4("##s", &v[start], lo, hi, "%.4g", flags);
    ImGui::PopID();
  }
  if (changed) set(name, FieldValue{std::vector<double>(v.begin(), v.end()), {}});
  // The typed value: refreshed from the live value unless being typed into or refused.
  std::string& buf = typed_[name];
  if (active_ != name && errors_[name].empty()) buf = format_value(current);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::InputText("##typed", &buf, ImGuiInputTextFlags_EnterReturnsTrue)) {
    std::vector<double> parsed;
    const std::string why = parse_numbers(buf, parsed);
    if (!why.empty()) errors_[name] = why;
    else set(name, FieldValue{parsed, {}});
  }
  if (ImGui::IsItemActive()) active_ = name;
  else if (active_ == name) active_.clear();
  if (!errors_[name].empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("refused: %s", errors_[name].c_str());
    ImGui::PopStyleColor();
  }
  ImGui::PopID();
}

void Panel::drones_section() {
  const World& w = in_->session().world();
  const std::vector<char>& sel = in_->selected();
  const float list_height = std::min(150.0f, 22.0f * static_cast<float>(w.size()) + 8.0f);
  ImGui::BeginChild("drones", ImVec2(0, list_height), true);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const DroneRuntime& d = w.drone(i);
    ImGui::PushID(static_cast<int>(i));
    const Eigen::Vector3f c = d.desc->color.cast<float>();
    ImGui::ColorButton("##c", ImVec4(c.x(), c.y(), c.z(), 1.0f), ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
    ImGui::SameLine();
    char text[160];
    std::snprintf(text, sizeof text, "%s  (%s, %s)%s", d.desc->name.c_str(), d.desc->model->name.c_str(),
                  ctrl::to_string(d.controller->config().type), d.crashed ? "  CRASHED" : "");
    if (d.crashed) ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    if (ImGui::Selectable(text, sel[i] != 0)) {
      // Click: only this one; Ctrl+click: add or remove it.
      InputEvent e;
      e.kind = InputEvent::Kind::select;
      const bool add = ImGui::GetIO().KeyCtrl;
      for (std::size_t k = 0; k < w.size(); ++k) {
        const bool on = add ? (k == i ? !sel[k] : sel[k] != 0) : k == i;
        if (on) e.names.push_back(w.drone(k).desc->name);
      }
      in_->handle(e);
    }
    if (d.crashed) {
      ImGui::PopStyleColor();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s at t = %.2f s", d.crash_reason.c_str(), d.crash_time);
    }
    ImGui::PopID();
  }
  ImGui::EndChild();
  if (ImGui::Button("All")) key("a");
  ImGui::SameLine();
  if (ImGui::Button("Next (Tab)")) key("tab");
  ImGui::SameLine();
  ImGui::TextDisabled("Ctrl+click: several");
}

void Panel::target_section(std::size_t f) {
  const DroneRuntime& d = in_->session().world().drone(f);
  const Eigen::Vector3d t = d.setpoint.p_W;
  field("target x, y, z (m)", "target", vec(t), -10.0f, 10.0f);
  field("yaw (rad)", "yaw", numbers({d.setpoint.yaw}), static_cast<float>(-M_PI), static_cast<float>(M_PI));
  bool ground = in_->ground_picking();
  if (ImGui::Checkbox("click picks the ground (G)", &ground)) key("g");
  if (!d.waypoints.empty()) ImGui::Text("%zu waypoint(s) queued (shift-click adds)", d.waypoints.size());
}

void Panel::controller_section(std::size_t f) {
  const ctrl::ControllerConfig& c = in_->config(f);
  const ctrl::ControllerConfig& m = in_->session().world().drone(f).desc->model->controller;
  const auto combo = [&](const char* label, const std::string& name, const FieldValue& cur) {
    const FieldSpec* spec = find_field(name);
    if (ImGui::BeginCombo(label, cur.text.c_str())) {
      for (const std::string& choice : spec->choices) {
        if (ImGui::Selectable(choice.c_str(), choice == cur.text)) set(name, FieldValue{{}, choice});
      }
      ImGui::EndCombo();
    }
    if (!errors_[name].empty()) ImGui::TextColored(kRed, "refused: %s", errors_[name].c_str());
  };
  combo("controller", "type", controller_field(c, "type"));
  combo("attitude law", "attitude", controller_field(c, "attitude"));
  // Sliders span four times the model's defaults, or further when a typed value (which may go up
  // to the hard limits) lies beyond: the slider then shows where it is rather than pinned at its end.
  const auto span = [&](const Eigen::Vector3d& model, const char* name) {
    const FieldValue now = controller_field(c, name);
    const double most = now.numbers.empty() ? 0.0 : *std::max_element(now.numbers.begin(), now.numbers.end());
    return static_cast<float>(std::max({1e-3, 4.0 * model.maxCoeff(), 1.25 * most}));
  };
  // Gains the drone's controller does not use are greyed out, with the reason in the heading.
  const bool cascaded = c.type == ctrl::ControllerType::cascaded, lqr = c.type == ctrl::ControllerType::lqr;
  const std::string unused = std::string(" (not used by ") + ctrl::to_string(c.type) + ")";
  ImGui::BeginDisabled(!cascaded);
  if (ImGui::TreeNodeEx(("position PID (per axis x, y, z)" + (cascaded ? std::string() : unused) + "###pid").c_str(),
                        ImGuiTreeNodeFlags_DefaultOpen)) {
    field("kp (N/m)", "gains.kp", controller_field(c, "gains.kp"), 0.0f, span(m.position.kp, "gains.kp"));
    field("ki (N/(m s))", "gains.ki", controller_field(c, "gains.ki"), 0.0f, span(m.position.ki, "gains.ki"));
    field("kd (N/(m/s))", "gains.kd", controller_field(c, "gains.kd"), 0.0f, span(m.position.kd, "gains.kd"));
    field("i_limit (N)", "gains.i_limit", controller_field(c, "gains.i_limit"), 0.0f,
          span(Eigen::Vector3d::Constant(m.position.i_limit), "gains.i_limit"));
    field("i_zone (m): integrate within", "gains.i_zone", controller_field(c, "gains.i_zone"), 0.01f, 2.0f, true);
    field("tilt_limit (rad)", "gains.tilt_limit", controller_field(c, "gains.tilt_limit"), 0.05f, static_cast<float>(M_PI / 2));
    bool aw = c.position.anti_windup;
    if (ImGui::Checkbox("anti-windup", &aw)) set("gains.anti_windup", numbers({aw ? 1.0 : 0.0}));
    ImGui::TreePop();
  }
  if (ImGui::TreeNodeEx("approach (1000 = none)", ImGuiTreeNodeFlags_DefaultOpen)) {
    // Four times the model's deceleration, as the other sliders; 20 m/s^2 when it has none.
    const double brake = std::isfinite(m.position.brake_accel) ? std::max(1.0, 4.0 * m.position.brake_accel) : 20.0;
    field("brake_accel (m/s^2): plan to brake at", "gains.brake_accel", controller_field(c, "gains.brake_accel"), 0.1f,
          static_cast<float>(brake), true);
    field("max_position_error (m): error cap", "gains.max_position_error", controller_field(c, "gains.max_position_error"), 0.05f, 20.0f,
          true);
    bool ff = c.position.rate_feedforward;
    if (ImGui::Checkbox("rate feed-forward (w_d = dR_d/dt)", &ff)) set("gains.rate_feedforward", numbers({ff ? 1.0 : 0.0}));
    ImGui::TreePop();
  }
  if (ImGui::TreeNodeEx("attitude (roll, pitch, yaw)", ImGuiTreeNodeFlags_DefaultOpen)) {
    field("k_R (N m/rad)", "gains.k_R", controller_field(c, "gains.k_R"), 0.0f, span(m.attitude_gains.k_R, "gains.k_R"));
    field("k_w (N m/(rad/s))", "gains.k_w", controller_field(c, "gains.k_w"), 0.0f, span(m.attitude_gains.k_w, "gains.k_w"));
    ImGui::TreePop();
  }
  ImGui::EndDisabled();
  ImGui::BeginDisabled(!lqr);
  if (ImGui::TreeNodeEx(("LQR weights (CARE solved again on change)" + (lqr ? std::string() : unused) + "###lqrweights").c_str(),
                        lqr ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
    field("Q: p, v, rotation, w (x, y, z each)", "lqr.q", controller_field(c, "lqr.q"), 1e-3f, 1e4f, true);
    field("R: thrust, tau x, y, z", "lqr.r", controller_field(c, "lqr.r"), 1e-3f, 1e4f, true);
    ImGui::TreePop();
  }
  ImGui::EndDisabled();
}

void Panel::obstacles_section() {
  const World& w = in_->session().world();
  const std::vector<ObstacleDesc>& obstacles = w.obstacles();
  const char* shapes[] = {"box", "cylinder", "sphere", "mesh"};
  const float height = std::min(140.0f, 18.0f * static_cast<float>(obstacles.size()) + 8.0f);
  ImGui::BeginChild("obstacles", ImVec2(0, height), true);
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const ObstacleDesc& o = obstacles[k];
    const Eigen::Vector3d p = w.obstacle_position(k);
    ImGui::Text("%s  %s  at (%.1f, %.1f, %.1f)%s", o.name.c_str(), shapes[static_cast<int>(o.shape)], p.x(), p.y(), p.z(),
                o.trajectory ? "  moving" : "");
  }
  ImGui::EndChild();
  int hits = 0;
  for (std::size_t i = 0; i < w.size(); ++i) hits += w.drone(i).obstacle_collisions;
  ImGui::Text("%zu obstacles, %d drone contacts with them so far", obstacles.size(), hits);
}

void Panel::sensors_section() {
  const std::vector<std::size_t> sel = in_->selection();
  if (sel.empty()) {
    ImGui::TextDisabled("select a drone to see its sensors");
    return;
  }
  const World& w = in_->session().world();
  ImGui::Text("%s (drawn in the view: ranges green, lidar points magenta)", w.drone(sel.front()).desc->name.c_str());
  bool any = false;
  if (inset_) {
    for (const CameraImage& c : inset_->cameras().images()) {
      if (c.drone != sel.front()) continue;
      any = true;
      ImGui::Text("%s (camera %dx%d, %.0f Hz): frame %ld", c.desc->name.c_str(), c.desc->width, c.desc->height, c.desc->rate_hz,
                  c.samples - 1);
      if (!inset_->shown) {
        ImGui::SameLine();
        if (ImGui::SmallButton("show")) inset_->shown = true;
      }
    }
  }
  const std::vector<SensorReading> none;
  for (const SensorReading& r : in_->session().sensors() ? in_->session().sensors()->readings() : none) {
    if (r.drone != sel.front()) continue;
    any = true;
    const char* name = r.desc->name.c_str();
    switch (r.desc->type) {
      case SensorDesc::Type::range:
        ImGui::Text("%s (range): %.3f m%s", name, r.range, r.hit ? "" : "  (nothing: max_range)");
        break;
      case SensorDesc::Type::lidar:
        ImGui::Text("%s (lidar): %zu of %d rays hit, scan %ld", name, r.points.size() / 3, r.desc->rays(), r.samples - 1);
        break;
      case SensorDesc::Type::imu:
        ImGui::Text("%s (imu): a (%.2f, %.2f, %.2f) m/s2", name, r.accel.x(), r.accel.y(), r.accel.z());
        ImGui::Text("    w (%.3f, %.3f, %.3f) rad/s", r.gyro.x(), r.gyro.y(), r.gyro.z());
        break;
      case SensorDesc::Type::camera:
        break;
    }
  }
  if (!any) ImGui::TextDisabled("no sensors on this drone");
}

void Panel::world_section(LoopState& loop) {
  const WindDesc& wind = in_->session().world().wind_desc();
  field("wind velocity (m/s)", "wind.velocity", vec(wind.velocity), -10.0f, 10.0f);
  field("turbulence (m/s)", "wind.turbulence", numbers({wind.turbulence}), 0.0f, 3.0f);
  ImGui::TextUnformatted("push the selected drones (P)");
  float dir[3] = {static_cast<float>(in_->push_delta_v.x()), static_cast<float>(in_->push_delta_v.y()),
                  static_cast<float>(in_->push_delta_v.z())};
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderFloat3("##push", dir, -5.0f, 5.0f, "%.2f m/s"))
    in_->push_delta_v = Eigen::Vector3f(dir[0], dir[1], dir[2]).cast<double>();
  if (ImGui::Button("Push")) key("p");
  ImGui::SameLine();
  if (ImGui::Button(in_->session().paused() ? "Resume (Space)" : "Pause (Space)")) key("space");
  ImGui::SameLine();
  if (ImGui::Button("Step (.)")) key("period");
  ImGui::SameLine();
  if (ImGui::Button("Reset (R)")) key("r");
  float speed = static_cast<float>(loop.speed);
  ImGui::SetNextItemWidth(200);
  if (ImGui::SliderFloat("speed (x real time)", &speed, 0.1f, 10.0f, "%.2g", ImGuiSliderFlags_Logarithmic)) loop.speed = speed;
  ImGui::Checkbox("as fast as possible", &loop.as_fast_as_possible);
}

namespace {

/// The current window's background, below its title bar, less the rectangles in `covered` (rows
/// of one width, top to bottom: the plots), into the background draw list.
void plots_background(const std::vector<std::pair<ImVec2, ImVec2>>& covered) {
  const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  const float x0 = pos.x, x1 = pos.x + size.x, y0 = pos.y + ImGui::GetFrameHeight(), y1 = pos.y + size.y;
  ImU32 colour = ImGui::GetColorU32(ImGuiCol_WindowBg);
  colour = (colour & ~IM_COL32_A_MASK) | (static_cast<ImU32>(kPlotsBgAlpha * 255.0f + 0.5f) << IM_COL32_A_SHIFT);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const auto fill = [&](float ax, float ay, float bx, float by) {
    ax = std::max(ax, x0), ay = std::max(ay, y0), bx = std::min(bx, x1), by = std::min(by, y1);
    if (bx > ax && by > ay) dl->AddRectFilled(ImVec2(ax, ay), ImVec2(bx, by), colour);
  };
  // What of the plots shows: within the window's clip rectangle (a window smaller than its
  // plots scrolls them).
  const ImVec2 clip0 = ImGui::GetWindowDrawList()->GetClipRectMin(), clip1 = ImGui::GetWindowDrawList()->GetClipRectMax();
  if (covered.empty()) return fill(x0, y0, x1, y1);
  const float left = std::max(covered.front().first.x, clip0.x), right = std::min(covered.front().second.x, clip1.x);
  if (right <= left) return fill(x0, y0, x1, y1);
  fill(x0, y0, left, y1);
  fill(right, y0, x1, y1);
  float y = y0;
  for (const auto& [a, b] : covered) {
    const float top = std::max(a.y, clip0.y), bottom = std::min(b.y, clip1.y);
    if (bottom <= top) continue;
    fill(left, y, right, top);
    y = std::max(y, bottom);
  }
  fill(left, y, right, y1);
}

}  // namespace

void Panel::plots_window(int width, int height, bool background_around) {
  // Its own window, movable, resizable and collapsible (or closed: the panel's checkbox), first
  // placed in the 3D view's lower left, where the default cameras leave the foreground ground
  // (placed again when the window's size changes), so gains and their effect are seen together
  // without scrolling.
  const float pw = panel_width(width);
  const float w = std::min(kPlotsWidth, std::max(200.0f, 0.45f * (static_cast<float>(width) - pw)));
  const float h = std::min(480.0f, 0.5f * static_cast<float>(height));
  const ImGuiCond when = (width != plots_placed_w_ || height != plots_placed_h_) ? ImGuiCond_Always : ImGuiCond_Appearing;
  plots_placed_w_ = width;
  plots_placed_h_ = height;
  ImGui::SetNextWindowPos(ImVec2(8.0f, static_cast<float>(height) - h - 8.0f), when);
  ImGui::SetNextWindowSize(ImVec2(w, h), when);
  const World& world = in_->session().world();
  const std::size_t drone = hist_drone_ < world.size() ? hist_drone_ : 0;
  const std::string title = "Plots: " + world.drone(drone).desc->name + " (last 10 s)###plots";
  // The window's background (its style's colour at 0.8 alpha over the view) is drawn here, in
  // the background draw list, and only where the plots leave it showing: the plots are opaque,
  // and on software GL every pixel drawn costs (drawn whole, under them, it was 3-5 % of the
  // click demo's frame). The same pixels, less the ones drawn for nothing.
  // (A transparent background draws nothing and keeps the border, which NoBackground leaves out.)
  ImGui::SetNextWindowBgAlpha(background_around ? 0.0f : kPlotsBgAlpha);
  if (!ImGui::Begin(title.c_str(), &show_plots_, ImGuiWindowFlags_NoFocusOnAppearing)) {
    ImGui::End();
    return;
  }
  const History& hs = hist_;
  // The rest of the window's height, shared out by weight.
  const float avail = std::max(180.0f, ImGui::GetContentRegionAvail().y - 6.0f * ImGui::GetStyle().ItemSpacing.y - 4.0f);
  const bool imu = !hs.imu[0].empty() && hs.imu[0].size() == hs.t.size();
  const auto rows = [&](float weight) { return avail * weight / (imu ? 8.2f : 7.0f); };
  std::vector<std::pair<ImVec2, ImVec2>> drawn;  // the plots' rectangles, top to bottom
  // Per axis: the position (solid) over its reference (faint), at least 10 cm tall.
  drawn.push_back(
      plot("x, reference (faint), m", hs.t, {{&hs.xr, IM_COL32(230, 80, 70, 110)}, {&hs.x, kAxisColours[0]}}, rows(1.0f), 0.1f));
  drawn.push_back(plot("y, m", hs.t, {{&hs.yr, IM_COL32(90, 190, 90, 110)}, {&hs.y, kAxisColours[1]}}, rows(1.0f), 0.1f));
  drawn.push_back(plot("z, m", hs.t, {{&hs.zr, IM_COL32(90, 140, 240, 110)}, {&hs.z, kAxisColours[2]}}, rows(1.0f), 0.1f));
  drawn.push_back(plot("tilt (orange), att. error, deg", hs.t,
                       {{&hs.tilt, IM_COL32(240, 160, 60, 255)}, {&hs.att_err, IM_COL32(230, 230, 230, 255)}}, rows(1.3f), 2.0f));
  const QuadrotorModel& m = world.drone(drone).quad->model();
  drawn.push_back(plot("thrust, N", hs.t, {{&hs.thrust, IM_COL32(200, 120, 240, 255)}}, rows(1.2f),
                       static_cast<float>(0.1 * m.mass * world.scene().world.gravity)));
  drawn.push_back(
      plot("rotor speeds, rad/s (red: beyond limits)", hs.t,
           {{&hs.w[0], kAxisColours[0]}, {&hs.w[1], kAxisColours[1]}, {&hs.w[2], kAxisColours[2]}, {&hs.w[3], IM_COL32(230, 200, 60, 255)}},
           rows(1.5f), 1.0f, static_cast<float>(m.w_min), static_cast<float>(m.w_max)));
  if (imu) {
    drawn.push_back(plot("IMU specific force x, y, z, m/s^2", hs.t,
                         {{&hs.imu[0], kAxisColours[0]}, {&hs.imu[1], kAxisColours[1]}, {&hs.imu[2], kAxisColours[2]}}, rows(1.2f), 1.0f));
  }
  if (background_around) plots_background(drawn);
  ImGui::End();
}

void Panel::metrics_section(std::size_t f, LoopState& loop) {
  const Session& s = in_->session();
  const DroneRuntime& d = s.world().drone(f);
  const ctrl::StepMetrics m = s.metrics(f).step();
  const auto show = [](const char* name, double v, const char* unit) {
    if (std::isfinite(v)) ImGui::Text("%-14s %8.3f %s", name, v, unit);
    else ImGui::Text("%-14s %8s", name, "-");
  };
  ImGui::Text("step of t = %.2f s (%.2f m)", d.target_changed_at, (d.setpoint.p_W - d.position_at_change).norm());
  show("overshoot", m.overshoot_pct, "%");
  show("rise", m.rise_time_s, "s");
  show("settling (2%)", m.settling_time_s, "s");
  // Until the step has settled there is no steady error yet: the error now is shown instead.
  if (std::isfinite(m.settling_time_s)) show("steady error", m.steady_state_error, "m");
  else show("error now", (d.quad->position() - d.setpoint.p_W).norm(), "m");
  if (loop.fps > 0.0) {
    if (s.paused()) {
      // Paused, a single step (.) must show: the time to the tick.
      ImGui::Text("t = %.3f s (tick %ld)   %.0f fps   PAUSED", s.world().time(), s.ticks(), loop.fps);
    } else {
      ImGui::Text("t = %.2f s   %.0f fps   %.2fx real time", s.world().time(), loop.fps, loop.rtf);
    }
    // The 3D view's resolution (the panel stays at the window's): automatic on software GL.
    float scale = static_cast<float>(loop.render_scale);
    ImGui::SetNextItemWidth(160.0f);
    if (ImGui::SliderFloat("view resolution", &scale, 0.25f, 1.0f, "%.2f")) {
      loop.render_scale = scale;
      loop.auto_scale = false;
    }
    ImGui::SameLine();
    ImGui::Checkbox("auto", &loop.auto_scale);
  } else {
    ImGui::Text("t = %.2f s   (headless frame)%s", s.world().time(), s.paused() ? "   PAUSED" : "");
  }
  // One line kept for the latest note (a refused input, or the session's last message), blank
  // when there is none: a refusal no longer pushes the panel down under the cursor.
  // A note (a click that ended a trajectory, a script that replaced a target, a screenshot) shows
  // for kNoteSeconds.
  constexpr double kNoteSeconds = 6.0;
  if (!in_->last_error().empty()) ImGui::TextColored(kRed, "input refused: %s", in_->last_error().c_str());
  else if (!in_->note().empty() && s.wall_seconds() - in_->note_time() < kNoteSeconds)
    ImGui::TextColored(kYellow, "%s", in_->note().c_str());
  else if (!s.messages().empty()) ImGui::TextColored(kRed, "%s", s.messages().back().c_str());
  else ImGui::TextUnformatted("");
}

double next_render_scale(double scale, double fps) {
  constexpr double kStep = 0.05;
  if (!(fps > 0.0)) return scale;
  double next = scale;
  if (fps < 0.9 * LoopState::kTargetFps) {
    // The cost follows the pixel count: scale^2 in proportion to the frame rate's shortfall.
    next = scale * std::sqrt(fps / LoopState::kTargetFps);
    next = std::floor(next / kStep + 1e-9) * kStep;
  } else if (fps > 1.5 * LoopState::kTargetFps) {
    next = scale + kStep;
  }
  return std::clamp(next, LoopState::kMinScale, 1.0);
}

void Panel::poles_section(std::size_t f) {
  const ctrl::ControllerConfig& c = in_->config(f);
  const std::vector<double> key = poles_key(c);
  if (key != poles_key_) {
    poles_key_ = key;
    const World& w = in_->session().world();
    poles_ = ctrl::closed_loop_poles(c, w.drone(f).desc->model->vehicle(w.scene().world.gravity));
  }
  const ImVec2 size(ImGui::GetContentRegionAvail().x, 170.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos(), p1(p0.x + size.x, p0.y + size.y);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(25, 28, 34, 255));
  ImGui::Dummy(size);
  double reach = 1.0, slowest = -1e300;
  for (const auto& l : poles_) {
    reach = std::max({reach, std::abs(l.real()), std::abs(l.imag())});
    slowest = std::max(slowest, l.real());
  }
  // Axes scaled so the widest eigenvalue fits; the origin three quarters of the way to the right
  // (stable poles, on the left, need the room).
  const float ox = p0.x + 0.75f * size.x, oy = p0.y + 0.5f * size.y;
  const float scale = static_cast<float>(0.45 * size.y / reach);
  const float scale_x = std::min(scale, static_cast<float>(0.72 * size.x / reach));
  dl->AddLine(ImVec2(p0.x, oy), ImVec2(p1.x, oy), IM_COL32(90, 90, 90, 255));
  dl->AddLine(ImVec2(ox, p0.y), ImVec2(ox, p1.y), IM_COL32(90, 90, 90, 255));
  for (const auto& l : poles_) {
    const ImVec2 at(ox + scale_x * static_cast<float>(l.real()), oy - scale * static_cast<float>(l.imag()));
    const bool unstable = l.real() > -1e-9;
    const ImU32 col = unstable ? IM_COL32(255, 60, 50, 255) : IM_COL32(120, 220, 255, 255);
    dl->AddLine(ImVec2(at.x - 4, at.y - 4), ImVec2(at.x + 4, at.y + 4), col, 2.0f);
    dl->AddLine(ImVec2(at.x - 4, at.y + 4), ImVec2(at.x + 4, at.y - 4), col, 2.0f);
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "Re from %.3g 1/s", -0.75 * size.x / scale_x);
  dl->AddText(ImVec2(p0.x + 4, p1.y - 16), IM_COL32(170, 170, 170, 255), buf);
  if (poles_.empty()) {
    ImGui::TextColored(kRed, "no stabilising LQR design for these weights");
  } else if (slowest > -1e-9) {
    ImGui::TextColored(kRed, "unstable or marginal: largest real part %.3g 1/s", slowest);
  } else {
    ImGui::Text("%zu poles, dominant time constant %.3g s", poles_.size(), -1.0 / slowest);
  }
  ImGui::TextDisabled("linearised at hover, loops taken continuous");
}

namespace {

/// The mouse actions of the window, and its keys that are not input events; with key_table()
/// (engine/input.hpp) they are the panel's "Mouse and keys" and the F1 overlay.
const char* const kMouseHelp[][2] = {{"left click", "target for the selection (or select the drone under it)"},
                                     {"shift + left click", "append a waypoint"},
                                     {"right drag", "orbit"},
                                     {"middle drag, ctrl + right drag", "pan"},
                                     {"wheel", "zoom towards the cursor"},
                                     {"double click on a drone", "centre the view on it"},
                                     {"ctrl + left drag on a drone", "pull it with a spring to the cursor"}};
const char* const kWindowKeyHelp[][2] = {{"F12", "screenshot (PNG in --out DIR, else here)"}, {"Esc", "quit"}};

}  // namespace

void Panel::view_overlay(int view_width) {
  // The one-line hint, whether the camera follows, and the F1 help, over the 3D view's top left.
  if (in_->clicked() && !in_->help_shown() && !in_->following()) return;  // nothing to say
  ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(in_->help_shown() ? 0.85f : 0.45f);
  ImGui::SetNextWindowSizeConstraints(ImVec2(0, 0), ImVec2(static_cast<float>(view_width) - 20.0f, 10000.0f));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  ImGui::Begin("##view", nullptr, flags);
  if (in_->help_shown()) {
    ImGui::TextUnformatted("Mouse and keys (F1 or H to close)");
    keys_section();
  } else if (!in_->clicked()) {
    ImGui::TextUnformatted("Click the ground: the selected drone flies there.  Right-drag: orbit.  Wheel: zoom.  F1: all keys.");
  }
  if (in_->following()) ImGui::TextColored(kYellow, "FOLLOWING the selection (F: stop, V: reset view)");
  ImGui::End();
}

void Panel::keys_section() {
  if (!ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) return;
  const auto row = [](const char* what, const char* does) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextUnformatted(what);
    ImGui::TableSetColumnIndex(1);
    ImGui::TextUnformatted(does);
  };
  for (const auto& r : kMouseHelp) row(r[0], r[1]);
  for (const KeyInfo& k : key_table()) row(k.label, k.does);
  for (const auto& r : kWindowKeyHelp) row(r[0], r[1]);
  ImGui::EndTable();
}

void Panel::draw(int width, int height, LoopState& loop) {
  const std::size_t f = focus();
  if (f != last_focus_) {
    // Refusals and half-typed values belong to the drone they were made for.
    errors_.clear();
    typed_.clear();
    active_.clear();
    last_focus_ = f;
  }
  const float pw = panel_width(width);
  ImGui::SetNextWindowPos(ImVec2(static_cast<float>(width) - pw, 0.0f), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(pw, static_cast<float>(height)), ImGuiCond_Always);
  // A transparent background draws nothing (ImGui leaves out a fill of alpha 0).
  if (loop.panel_backdrop_cleared) ImGui::SetNextWindowBgAlpha(0.0f);
  ImGui::Begin("dronesim", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
  if (in_->session().world().size() == 0) {
    ImGui::End();
    return;
  }
  metrics_section(f, loop);
  if (ImGui::CollapsingHeader("Drones", ImGuiTreeNodeFlags_DefaultOpen)) drones_section();
  if (ImGui::CollapsingHeader("Target", ImGuiTreeNodeFlags_DefaultOpen)) target_section(f);
  if (ImGui::CollapsingHeader("Controller", ImGuiTreeNodeFlags_DefaultOpen)) controller_section(f);
  if (ImGui::CollapsingHeader("Poles at hover", ImGuiTreeNodeFlags_DefaultOpen)) poles_section(f);
  if (ImGui::CollapsingHeader("World", ImGuiTreeNodeFlags_DefaultOpen)) world_section(loop);
  if (!in_->session().world().obstacles().empty() && ImGui::CollapsingHeader("Obstacles")) obstacles_section();
  if ((in_->session().sensors() || inset_) && ImGui::CollapsingHeader("Sensors", ImGuiTreeNodeFlags_DefaultOpen)) sensors_section();
  if (ImGui::CollapsingHeader("Mouse and keys")) keys_section();
  ImGui::Checkbox("plots window", &show_plots_);
  ImGui::SameLine();
  if (ImGui::Button("Quit (Esc)")) loop.quit = true;
  ImGui::End();
  if (show_plots_) plots_window(width, height, loop.plots_background_around);
  if (loop.fps > 0.0) view_overlay(width - static_cast<int>(pw));
}

void Panel::draw_view_marks(const ViewMarks& marks) const {
  // Over the GL view, under every ImGui window. The camera's pixels are framebuffer pixels;
  // ImGui's are window pixels.
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  const ImVec2 fb = ImGui::GetIO().DisplayFramebufferScale;
  const auto screen = [&](const Eigen::Vector3f& p) -> std::optional<ImVec2> {
    const std::optional<Eigen::Vector2d> px = marks.camera.project(p.cast<double>());
    if (!px) return std::nullopt;
    return ImVec2(static_cast<float>(px->x()) / fb.x, static_cast<float>(px->y()) / fb.y);
  };
  const auto colour = [](const Eigen::Vector3f& c, int alpha) {
    const Eigen::Vector3f k = 255.0f * c.cwiseMax(0.0f).cwiseMin(1.0f);
    return IM_COL32(static_cast<int>(k.x()), static_cast<int>(k.y()), static_cast<int>(k.z()), alpha);
  };
  if (marks.list) {
    // Specks: a ring in the drone's colour (a minimum on-screen size).
    for (const Label& m : marks.list->markers) {
      if (const auto at = screen(m.at)) dl->AddCircle(*at, 7.0f, colour(m.colour, 230), 0, 2.0f);
    }
    for (const Label& l : marks.list->labels) {
      const auto at = screen(l.at);
      if (!at) continue;
      const ImVec2 size = ImGui::CalcTextSize(l.text.c_str());
      const ImVec2 p(at->x - 0.5f * size.x, at->y - size.y - 2.0f);
      dl->AddRectFilled(ImVec2(p.x - 2, p.y - 1), ImVec2(p.x + size.x + 2, p.y + size.y + 1), IM_COL32(0, 0, 0, 110), 3.0f);
      dl->AddText(p, colour(l.colour, 255), l.text.c_str());
    }
  }
  if (marks.drag_from && marks.drag_to) {
    const ImVec2 a(static_cast<float>(marks.drag_from->x()) / fb.x, static_cast<float>(marks.drag_from->y()) / fb.y);
    const ImVec2 b(static_cast<float>(marks.drag_to->x()) / fb.x, static_cast<float>(marks.drag_to->y()) / fb.y);
    dl->AddLine(a, b, IM_COL32(255, 140, 40, 255), 2.0f);
    dl->AddCircleFilled(b, 4.0f, IM_COL32(255, 140, 40, 255));
  }
}

}  // namespace dronesim
