#include "gui/window.hpp"

#include <epoxy/gl.h>

#include "render/gl_context.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "gui/camera_inset.hpp"
#include "gui/display_lost.hpp"
#include "gui/interaction.hpp"
#include "gui/overlay.hpp"
#include "gui/pacing.hpp"
#include "gui/panel.hpp"
#include "render/image.hpp"
#include "render/renderer.hpp"

namespace dronesim {
namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

/// DRONESIM_FRAME_PHASES=1: the median time of each part of a frame, printed at exit. Each part
/// ends with glFinish (llvmpipe rasterises when the work is flushed, so without it the cost of
/// the 3D view would show in the swap); that stalls the pipeline, so the frame rate printed
/// beside it is lower than without. DRONESIM_FRAME_PHASES=async leaves glFinish out: the parts
/// are then the main thread's own time, waits included (how the view's wait for the shadow map
/// was found). Off, it costs nothing.
class FramePhases {
 public:
  enum Phase { kSimulation, kScene, kShadowMap, kPanelBuild, kSwap, kView, kPanelDraw, kCount };
  FramePhases() : on_(std::getenv("DRONESIM_FRAME_PHASES") != nullptr) {}
  void start(double t) { last_ = t; }
  template <class Clock>
  void mark(Phase p, Clock clock) {
    if (!on_) return;
    static const bool finish = std::string(std::getenv("DRONESIM_FRAME_PHASES")) != "async";
    if (finish) glFinish();
    const double t = clock();
    times_[p].push_back(t - last_);
    last_ = t;
  }
  void print(int vertices, int indices) {
    if (!on_ || times_[kView].empty()) return;
    static const char* names[kCount] = {"simulation (and onboard cameras)",
                                        "snapshot and render list (CPU)",
                                        "shadow map",
                                        "panel built (ImGui, CPU)",
                                        "swap",
                                        "3D view (its other passes)",
                                        "panel drawn (GL)"};
    for (int p = 0; p < kCount; ++p) {
      std::sort(times_[p].begin(), times_[p].end());
      std::printf("frame phase: %-40s median %.2f ms\n", names[p], 1e3 * times_[p][times_[p].size() / 2]);
    }
    std::printf("frame phase: ImGui's last frame: %d vertices, %d indices\n", vertices, indices);
  }

 private:
  bool on_;
  double last_ = 0.0;
  std::vector<double> times_[kCount];
};

/// ImGui's font atlas sampled nearest instead of bilinear: text is drawn at whole pixels, so it
/// looks the same, and on llvmpipe, where every ImGui pixel samples the atlas (solid shapes its
/// white texel), the panel draws in about three quarters of the time (5.0 -> 3.7 ms at 1280x800).
/// Lines of whole-pixel width still use the atlas's baked lines (two triangles a segment, against
/// six as geometry); sampled nearest they lose their soft fringe and read as solid lines.
void nearest_font_sampling(ImGuiIO& io) {
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<std::uintptr_t>(io.Fonts->TexID)));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glBindTexture(GL_TEXTURE_2D, 0);
}

/// What the GLFW callbacks need; held by the window's user pointer.
struct WindowInput {
  Interaction* input = nullptr;
  LoopState* loop = nullptr;
  double press_x = 0, press_y = 0;  ///< where the left button went down, window pixels
  bool left_down = false;
  double scale = 1.0;             ///< framebuffer pixels per window pixel
  double last_click_time = -1e9;  ///< for double clicks
  Eigen::Vector2d last_click = Eigen::Vector2d::Zero();
  std::optional<std::size_t> dragged{};  ///< Ctrl + left drag: the drone being pulled
  bool screenshot = false;               ///< F12 asked for one
  /// Left-button presses and releases since the last frame, handled after ImGui::NewFrame, when
  /// ImGui knows whether the cursor is over one of its windows now. Decided in the callback, a
  /// click made as the cursor arrived over the panel (in the same frame) also reached the view.
  struct Button {
    int action, mods;
    double x, y;  ///< window pixels
  };
  std::vector<Button> buttons{};
};

WindowInput& state(GLFWwindow* w) { return *static_cast<WindowInput*>(glfwGetWindowUserPointer(w)); }

/// A press and release this close (window pixels) are a click, not a drag: a hand's jitter
/// while clicking stays under it, a deliberate drag does not.
constexpr double kClickPixels = 4.0;
/// Two clicks this close in time (s) and place (pixels) are a double click.
constexpr double kDoubleClickSeconds = 0.35, kDoubleClickPixels = 6.0;

void on_mouse_button(GLFWwindow* w, int button, int action, int mods) {
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  state(w).buttons.push_back({action, mods, x, y});
}

/// One left-button event, after ImGui::NewFrame (WantCaptureMouse is for the cursor as it is now).
void handle_button(WindowInput& s, const WindowInput::Button& b) {
  const int action = b.action, mods = b.mods;
  const double x = b.x, y = b.y;
  const Eigen::Vector2d pixel = Eigen::Vector2d(x, y) * s.scale;
  if (action == GLFW_PRESS) {
    s.left_down = !ImGui::GetIO().WantCaptureMouse;
    s.press_x = x;
    s.press_y = y;
    // Ctrl + left press on a drone: drag it by a spring to the cursor (MuJoCo's perturbation).
    if (s.left_down && (mods & GLFW_MOD_CONTROL)) s.dragged = s.input->pick(s.input->camera(), pixel);
    return;
  }
  if (s.dragged) {
    // Let go: the pull ends at the next tick (a zero push for one tick replaces it).
    InputEvent e;
    e.kind = InputEvent::Kind::push;
    e.drone = s.input->session().world().drone(*s.dragged).desc->name;
    e.duration = 1e-9;
    s.input->handle(e);
    s.dragged.reset();
    s.left_down = false;
    return;
  }
  // A click is a press and release in the 3D view that barely moved.
  if (!s.left_down) return;
  s.left_down = false;
  if (std::hypot(x - s.press_x, y - s.press_y) > kClickPixels) return;
  InputEvent e;
  e.kind = InputEvent::Kind::click;
  e.pixel = pixel;
  e.shift = (mods & GLFW_MOD_SHIFT) != 0;
  const std::optional<std::size_t> on_drone = s.input->pick(s.input->camera(), pixel);
  s.input->handle(e);
  // A double click on a drone centres the view on it.
  const double t = glfwGetTime();
  if (on_drone && t - s.last_click_time < kDoubleClickSeconds && (pixel - s.last_click).norm() < kDoubleClickPixels * s.scale) {
    InputEvent c;
    c.kind = InputEvent::Kind::key;
    c.key = "c";
    s.input->handle(c);
    s.last_click_time = -1e9;
    return;
  }
  s.last_click_time = t;
  s.last_click = pixel;
}

void on_scroll(GLFWwindow* w, double, double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  WindowInput& s = state(w);
  double x = 0, y = 0;
  glfwGetCursorPos(w, &x, &y);
  InputEvent e;
  e.kind = InputEvent::Kind::wheel;
  e.wheel = dy;
  e.pixel = Eigen::Vector2d(x, y) * s.scale;
  e.at_cursor = true;
  s.input->handle(e);
}

/// The GLFW key of an input event's key name (engine/input.hpp's key_table): letters are their
/// capitals' codes in GLFW, as are the space and the period.
int glfw_key(const std::string& name) {
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name == "space") return GLFW_KEY_SPACE;
  if (name == "period") return GLFW_KEY_PERIOD;
  if (name == "tab") return GLFW_KEY_TAB;
  if (name == "f1") return GLFW_KEY_F1;
  return GLFW_KEY_UNKNOWN;
}

void on_key(GLFWwindow* w, int key, int, int action, int) {
  if (action != GLFW_PRESS || ImGui::GetIO().WantCaptureKeyboard) return;
  WindowInput& s = state(w);
  // The window's own keys, not input events.
  if (key == GLFW_KEY_ESCAPE) {
    s.loop->quit = true;
    return;
  }
  if (key == GLFW_KEY_F12) {
    s.screenshot = true;
    return;
  }
  if (key == GLFW_KEY_H) key = GLFW_KEY_F1;  // H: the help too (F1 is taken on some desktops)
  for (const KeyInfo& k : key_table()) {
    if (glfw_key(k.name) != key) continue;
    InputEvent e;
    e.kind = InputEvent::Kind::key;
    e.key = k.name;
    s.input->handle(e);
    return;
  }
}

Image read_window(int width, int height) {
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(width) * height * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  return from_gl_rgba(raw.data(), width, height);
}

/// Pulls drone i towards the point under the cursor on the plane through it facing the camera,
/// with a spring of kPullPerS2 per metre per kilogram (MuJoCo's Ctrl + drag perturbation), at most
/// kMaxPullWeights of its weight. Renewed every frame; kPullSeconds outlasts a slow frame.
void pull(Interaction& input, std::size_t i, const Camera& camera, const Eigen::Vector2d& cursor) {
  constexpr double kPullPerS2 = 20.0, kMaxPullWeights = 2.0, kPullSeconds = 0.25;
  const World& w = input.session().world();
  const DroneRuntime& d = w.drone(i);
  const Eigen::Vector3d p = d.quad->position();
  const Ray ray = camera.ray(cursor.x(), cursor.y());
  const Eigen::Vector3d f = (camera.target() - camera.eye()).normalized();
  const double along = ray.dir.dot(f);
  if (along <= 1e-6) return;
  const Eigen::Vector3d to = ray.origin + ((p - ray.origin).dot(f) / along) * ray.dir;
  const double m = d.desc->model->mass, cap = kMaxPullWeights * m * w.scene().world.gravity;
  Eigen::Vector3d force = kPullPerS2 * m * (to - p);
  if (force.norm() > cap) force *= cap / force.norm();
  InputEvent e;
  e.kind = InputEvent::Kind::push;
  e.drone = d.desc->name;
  e.force = force;
  e.duration = kPullSeconds;
  input.handle(e);
}

/// Writes the window's image as DIR/screenshot-NNN.png (the run's --out folder, else the working
/// folder as dronesim-SCENE-NNN.png); returns the note for the panel.
std::string save_screenshot(const Image& image, const std::string& out_dir, const std::string& scene, int n) {
  char name[64];
  std::snprintf(name, sizeof name, "%03d.png", n);
  const std::string path = out_dir.empty() ? "dronesim-" + scene + "-" + name : out_dir + "/screenshot-" + name;
  try {
    write_png(path, image);
  } catch (const std::exception& e) {
    return std::string("screenshot not written: ") + e.what();
  }
  return "screenshot written: " + path;
}

std::string& last_glfw_error() {
  static std::string what;
  return what;
}

/// Owns GLFW and the window, so that every way out of run_window releases them.
struct Glfw {
  GLFWwindow* window = nullptr;
  Glfw(int width, int height, const std::string& title) {
    // GLFW's reason goes into our one line rather than onto stderr by itself.
    glfwSetErrorCallback([](int, const char* what) { last_glfw_error() = what; });
    if (!glfwInit()) {
      throw std::runtime_error("cannot open a window (" + last_glfw_error() + "): run under xvfb-run, or set DISPLAY");
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window) {
      glfwTerminate();
      throw std::runtime_error("cannot open an OpenGL 3.3 core window (" + last_glfw_error() + ")");
    }
    glfwMakeContextCurrent(window);
    pin_gl_drivers();
  }
  ~Glfw() {
    glfwDestroyWindow(window);
    glfwTerminate();
  }
};

}  // namespace

int run_window(const Scene& scene, const GuiOptions& options) {
  Glfw glfw(options.width, options.height, "dronesim - " + scene.name);
  GLFWwindow* window = glfw.window;
  // Frame-limited runs (CI, measurements) draw as fast as they can; a person gets vsync.
  glfwSwapInterval(options.max_frames > 0 ? 0 : 1);

  SessionOptions so;
  so.seed = options.seed;
  so.out_dir = options.out_dir;
  Session session(scene, so);
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(window, &fb_w, &fb_h);
  const auto view_width = [&](int w) { return std::max(64, w - static_cast<int>(panel_width(w))); };
  Interaction input(session, view_width(fb_w), fb_h);
  input.add_script(scene.inputs);
  session.add_listener(&input);
  if (!options.record.empty()) input.record_to(options.record);

  LoopState loop;
  loop.speed = options.speed;
  WindowInput callbacks{&input, &loop};
  glfwSetWindowUserPointer(window, &callbacks);
  // Ours first: the ImGui backend chains to the callbacks installed before it.
  glfwSetMouseButtonCallback(window, on_mouse_button);
  glfwSetScrollCallback(window, on_scroll);
  glfwSetKeyCallback(window, on_key);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330");
  Panel panel(input);
  session.add_listener(&panel);
  Renderer renderer(RenderOptions{view_width(fb_w), fb_h, 1024}, default_mesh_dir());
  // Onboard cameras draw with the window's context, at their own rates, as `run` does (and save
  // their images with --out where the scene asks); the inset shows the selected drone's.
  std::unique_ptr<OnboardCameras> cameras;
  std::unique_ptr<CameraInset> inset;
  if (OnboardCameras::needed(scene)) {
    cameras = std::make_unique<OnboardCameras>(scene, OnboardCameras::Options{options.out_dir, false}, false);
    session.add_observer(cameras.get());
    inset = std::make_unique<CameraInset>(*cameras, scene);
    panel.set_camera_inset(inset.get());
  }
  {
    const char* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string renderer_name = name ? name : "";
    loop.software_gl = renderer_name.find("llvmpipe") != std::string::npos || renderer_name.find("softpipe") != std::string::npos;
  }
  loop.auto_scale = options.render_scale <= 0.0 && loop.software_gl;
  loop.panel_backdrop_cleared = true;  // the window clears the panel's strip to panel_backdrop()
  loop.render_scale = options.render_scale > 0.0 ? options.render_scale : 1.0;
  const auto scaled = [&](int pixels) { return std::max(1, static_cast<int>(std::lround(pixels * loop.render_scale))); };
  Trails trails;

  double last = now(), fps_since = last, sim_since = session.world().time();
  Pacing pacing;
  FramePhases phases;
  long frames = 0, fps_frames = 0;
  int screenshots = 0;
  std::vector<double> frame_times;
  double prev_x = 0, prev_y = 0;
  glfwGetCursorPos(window, &prev_x, &prev_y);
  const double start = now();
  bool interrupted = false;
  // The window killed from outside: the files are completed as an interrupted run's.
  on_display_lost([&] {
    input.close_recording();
    session.finish(true);
    std::fprintf(stderr, "dronesim: the files hold the run up to t = %.3f s\n", session.world().time());
  });
  while (!glfwWindowShouldClose(window) && !loop.quit && (options.max_frames < 0 || frames < options.max_frames)) {
    if (options.interrupted && options.interrupted()) {
      interrupted = true;
      break;
    }
    glfwPollEvents();
    int win_w = 0, win_h = 0;
    glfwGetWindowSize(window, &win_w, &win_h);
    glfwGetFramebufferSize(window, &fb_w, &fb_h);
    callbacks.scale = win_w > 0 ? static_cast<double>(fb_w) / win_w : 1.0;
    input.set_viewport(view_width(fb_w), std::max(1, fb_h));
    renderer.resize(scaled(view_width(fb_w)), scaled(std::max(1, fb_h)));

    // Right drag orbits; middle drag or Ctrl + right drag pans (outside the panel).
    double x = 0, y = 0;
    glfwGetCursorPos(window, &x, &y);
    const bool right = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    const bool middle = glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    if ((right || middle) && !io.WantCaptureMouse && (x != prev_x || y != prev_y)) {
      const bool ctrl = glfwGetKey(window, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS || glfwGetKey(window, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
      InputEvent e;
      e.kind = InputEvent::Kind::drag;
      e.button = (middle || ctrl) ? 2 : 1;
      e.delta = Eigen::Vector2d(x - prev_x, y - prev_y) * callbacks.scale;
      input.handle(e);
    }
    prev_x = x;
    prev_y = y;

    // Advance the simulation: whole ticks, never faster than the loop asks (gui/pacing.hpp).
    const double t = now();
    const double wall_dt = t - last;
    last = t;
    pacing.speed = loop.speed;
    pacing.as_fast_as_possible = loop.as_fast_as_possible;
    phases.start(now());
    pacing.advance(session, wall_dt, now);
    phases.mark(FramePhases::kSimulation, now);

    // Draw: the 3D view into the renderer's framebuffer, copied to the window; the panel over it.
    Snapshot snap = take_snapshot(session.world());
    trails.record(snap, scene.camera.trail_seconds);
    mark_selection(snap, input);
    const Camera camera = input.camera(snap);
    RenderList list = renderer.render_list(snap, camera, scene.camera);
    if (session.sensors()) add_sensor_lines(list, session.world(), *session.sensors(), input.selected());
    // At render scale 1 the view is drawn straight into the window; scaled, into the renderer's
    // own framebuffer and copied up.
    const bool direct = renderer.options().width == view_width(fb_w) && renderer.options().height == fb_h;
    ViewMarks marks{&list, camera, std::nullopt, std::nullopt};
    if (callbacks.dragged) marks.drag_from = camera.project(snap.drones[*callbacks.dragged].p_W);
    if (marks.drag_from) {
      marks.drag_to = Eigen::Vector2d(x, y) * callbacks.scale;
      pull(input, *callbacks.dragged, camera, *marks.drag_to);
    }
    phases.mark(FramePhases::kScene, now);

    // The order of a frame follows software GL (llvmpipe), which shades on its own threads what
    // is flushed to it: the shadow map is drawn and flushed first, and shaded while the panel is
    // built on the CPU; the frame before is shown (the swap waits for its pixels); the view,
    // which samples the map, is flushed on its own and shaded while the panel's triangles are
    // binned; the panel is flushed in turn and shaded while the next frame is simulated.
    renderer.draw_shadow_map(list);
    phases.mark(FramePhases::kShadowMap, now);

    // The panel, built on the CPU (ImGui::Render makes its draw lists; GL draws them below).
    ImGui_ImplOpenGL3_NewFrame();
    if (frames == 0) nearest_font_sampling(io);
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    for (const WindowInput::Button& b : callbacks.buttons) handle_button(callbacks, b);
    callbacks.buttons.clear();
    panel.draw_view_marks(marks);
    panel.draw(fb_w, fb_h, loop);
    if (inset && !input.selection().empty()) inset->draw(input.selection().front());
    ImGui::Render();
    phases.mark(FramePhases::kPanelBuild, now);

    if (!direct) renderer.draw(list, true);
    if (frames > 0) glfwSwapBuffers(window);
    phases.mark(FramePhases::kSwap, now);

    // Profiling: DRONESIM_SKIP_PASSES with i leaves out the ImGui pass (renderer.cpp has the others).
    static const char* skip = std::getenv("DRONESIM_SKIP_PASSES") ? std::getenv("DRONESIM_SKIP_PASSES") : "";
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fb_w, fb_h);
    if (direct) renderer.draw_to_window(list, view_width(fb_w), fb_h, true);
    else renderer.blit_to_window(view_width(fb_w), fb_h);
    // The panel's strip only, after the view (ahead of it the view's wait for the shadow map
    // would have waited for this clear too).
    glViewport(0, 0, fb_w, fb_h);
    glEnable(GL_SCISSOR_TEST);
    glScissor(view_width(fb_w), 0, std::max(0, fb_w - view_width(fb_w)), fb_h);
    const std::array<float, 3> backdrop = panel_backdrop();
    glClearColor(backdrop[0], backdrop[1], backdrop[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    glFlush();
    phases.mark(FramePhases::kView, now);

    if (!std::strchr(skip, 'i')) ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    glFlush();

    ++frames;
    ++fps_frames;
    if (t - fps_since >= 0.5) {
      loop.fps = static_cast<double>(fps_frames) / (t - fps_since);
      // Simulated over wall time across the same half second, uncapped: the pacing's 0.1 s cap
      // on a frame's time made a slow frame look like real time (1.00x shown at 0.26x).
      const double sim_now = session.world().time();
      if (sim_now >= sim_since) loop.rtf = (sim_now - sim_since) / (t - fps_since);
      sim_since = sim_now;  // (after a reset time went back: the next window measures again)
      fps_frames = 0;
      fps_since = t;
      if (loop.auto_scale) loop.render_scale = next_render_scale(loop.render_scale, loop.fps);
    }
    frame_times.push_back(now() - t);
    if (options.max_frames > 0 && frames == options.max_frames && !options.screenshot.empty()) {
      write_png(options.screenshot, read_window(fb_w, fb_h));
    }
    if (callbacks.screenshot) {
      callbacks.screenshot = false;
      input.set_note(save_screenshot(read_window(fb_w, fb_h), options.out_dir, scene.name, ++screenshots));
    }
    phases.mark(FramePhases::kPanelDraw, now);
  }
  if (frames > 0) glfwSwapBuffers(window);  // the last frame, shown
  phases.print(io.MetricsRenderVertices, io.MetricsRenderIndices);
  on_display_lost({});
  const double elapsed = now() - start;
  input.close_recording();
  session.finish(interrupted);

  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();

  std::sort(frame_times.begin(), frame_times.end());
  const double median = frame_times.empty() ? 0.0 : frame_times[frame_times.size() / 2];
  std::printf(
      "%s: %ld frames in %.2f s: %.1f fps (median frame %.1f ms, %zu drones, %dx%d), %.3f s simulated; "
      "the panel's last real-time figure %.2fx\n",
      scene.name.c_str(), frames, elapsed, static_cast<double>(frames) / std::max(1e-9, elapsed), 1e3 * median, session.world().size(),
      fb_w, fb_h, session.world().time(), loop.rtf);
  return 0;
}

}  // namespace dronesim
