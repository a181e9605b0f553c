// The GUI: the panel drawn into a headless frame (the fifth golden), the real window under
// xvfb-run (screenshot not blank), and a session recorded in the window with synthetic input
// (xdotool) replayed headless with identical telemetry. On CI these run, never skip: a missing
// xvfb-run or xdotool is a failure (tools/setup.sh installs both).
#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include "engine/runner.hpp"
#include "golden.hpp"
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <yaml-cpp/yaml.h>

#include "gui/camera_inset.hpp"
#include "gui/interaction.hpp"
#include "gui/overlay.hpp"
#include "gui/panel.hpp"
#include "gui/polyline.hpp"
#include "render/capture.hpp"
#include "render/gl_context.hpp"
#include "render/onboard.hpp"
#include "render/renderer.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

/// Runs a shell command; returns its exit status.
int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool on_path(const std::string& program) { return !find_on_path(program).empty(); }

/// Fraction of pixels that differ from the first one by more than a few levels.
double not_blank(const Image& img) {
  long differ = 0;
  const std::uint8_t* first = img.at(0, 0);
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* p = img.at(x, y);
      if (std::abs(p[0] - first[0]) + std::abs(p[1] - first[1]) + std::abs(p[2] - first[2]) > 12) ++differ;
    }
  }
  return static_cast<double>(differ) / (static_cast<double>(img.width) * img.height);
}

/// The panel drawn by ImGui into a renderer's framebuffer, as the window draws it: an ImGui
/// context while it lives; each frame drawn three times (the windows' sizes settle in a frame)
/// over what `under` draws, the last one read back.
class PanelFrames {
 public:
  PanelFrames(Renderer& renderer, Panel& panel) : renderer_(renderer), panel_(panel), context_(ImGui::CreateContext()) {
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ready_ = ImGui_ImplOpenGL3_Init("#version 330");
  }
  ~PanelFrames() {
    if (ready_) ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext(context_);
  }
  PanelFrames(const PanelFrames&) = delete;
  PanelFrames& operator=(const PanelFrames&) = delete;
  bool ready() const { return ready_; }
  Image frame(LoopState loop, const std::function<void()>& under) {
    Image out;
    for (int k = 0; k < 3; ++k) {
      under();
      renderer_.bind_framebuffer();
      ImGui::GetIO().DisplaySize = ImVec2(static_cast<float>(renderer_.options().width), static_cast<float>(renderer_.options().height));
      ImGui::GetIO().DeltaTime = 1.0f / 30.0f;
      ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      panel_.draw(renderer_.options().width, renderer_.options().height, loop);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      out = renderer_.read_back();
    }
    return out;
  }

 private:
  Renderer& renderer_;
  Panel& panel_;
  ImGuiContext* context_;
  bool ready_ = false;
};

/// The panel scene flown to time t, with a panel listening and a 900 x 600 renderer to draw the
/// panel over.
struct PanelScene {
  explicit PanelScene(double t) {
    session.add_listener(&panel);
    session.step_until(t);
  }
  Scene s = load_scene(test::source_path("tests/scenes/render_panel.yaml"));
  HeadlessGl gl;
  Session session{s, {}};
  Interaction input{session, 900, 600};
  Panel panel{input};
  Renderer renderer{RenderOptions{900, 600}, default_mesh_dir()};
  PanelFrames frames{renderer, panel};
};

}  // namespace

TEST(Golden, FrameWithThePanelOpen) {
  // GIVEN the panel scene with its scripted click, waypoint and gain change
  const Scene s = load_scene(test::source_path("tests/scenes/render_panel.yaml"));
  HeadlessGl gl;
  Session session(s, {});
  Interaction input(session, 900, 600);
  input.add_script(s.inputs);
  session.add_listener(&input);
  Renderer renderer(RenderOptions{900, 600}, default_mesh_dir());
  PanelOverlay overlay(input);
  // WHEN it flies and a frame is drawn with the panel over it, as `run --gui-overlay` does
  Image frame;
  for (double t : {0.5, 1.0, 1.5}) {
    session.step_until(t);
    Snapshot snap = take_snapshot(session.world());
    mark_selection(snap, input);
    renderer.draw(snap, input.camera(snap), s.camera);
    renderer.bind_framebuffer();
    overlay.draw(900, 600, 0.5);
    frame = renderer.read_back();
  }
  // THEN the gain change reached the controller, and the frame matches the golden
  EXPECT_EQ(session.world().drone(0).controller->config().position.kp, Eigen::Vector3d(9, 9, 10));
  EXPECT_EQ(session.world().drone(0).waypoints.size() + 1, 2u);
  test::expect_matches_golden("panel", frame);
}

TEST(Panel, TheCameraInsetShowsTheSelectedDronesCameraInEachChannel) {
  // GIVEN a drone with a small camera facing a wall 3 m ahead and a ball, its frames taken with
  // the context the inset draws with (as in the window)
  const Scene s = load_scene(YAML::Load(R"(
name: inset
drones:
  - name: d
    model: crazyflie
    position: [0, 0, 1]
    sensors: [{type: camera, name: fpv, size: [32, 24], fov_deg: 90, rate_hz: 30, channels: [rgb, depth, segmentation]}]
obstacles:
  - {name: wall, shape: box, size: [0.2, 8, 4], position: [3, 0, 2], color: [0.8, 0.78, 0.74]}
  - {name: ball, shape: sphere, radius: 0.3, position: [1.5, 0.4, 1.0], color: [0.3, 0.6, 0.9]}
)"),
                             test::source_path("scenes/inset.yaml"));
  HeadlessGl gl;
  Session session(s, {});
  OnboardCameras cameras(s, {}, false);
  session.add_observer(&cameras);
  session.step_until(0.05);
  const CameraImage& img = cameras.images()[0];
  ASSERT_GT(img.samples, 0);
  Renderer renderer(RenderOptions{700, 500}, default_mesh_dir());
  ImGuiContext* context = ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ASSERT_TRUE(ImGui_ImplOpenGL3_Init("#version 330"));
  CameraInset inset(cameras, s);
  const auto frame = [&] {
    Image out;
    for (int k = 0; k < 3; ++k) {  // an auto-sized window takes a frame to find its size
      renderer.draw(take_snapshot(session.world()), Camera(), s.camera);
      renderer.bind_framebuffer();
      ImGui::GetIO().DisplaySize = ImVec2(700, 500);
      ImGui::GetIO().DeltaTime = 1.0f / 30.0f;
      ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      inset.draw(0);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      out = renderer.read_back();
    }
    return out;
  };
  // WHEN the inset is drawn in each channel THEN every sensor pixel shows, scaled up, exactly
  const Image depth = depth_as_grey(img), seg = segmentation_as_colours(img);
  for (const auto& [channel, expected] : {std::pair{CameraInset::Channel::rgb, &img.rgb}, std::pair{CameraInset::Channel::depth, &depth},
                                          std::pair{CameraInset::Channel::segmentation, &seg}}) {
    inset.set_channel(channel);
    const Image shot = frame();
    const CameraInset::Placement at = inset.placement();
    ASSERT_GT(at.scale, 2.0f);
    int wrong = 0;
    for (int y = 0; y < 24; ++y) {
      for (int x = 0; x < 32; ++x) {
        const std::uint8_t* want = expected->at(x, y);
        const std::uint8_t* got = shot.at(static_cast<int>(at.x + (static_cast<float>(x) + 0.5f) * at.scale),
                                          static_cast<int>(at.y + (static_cast<float>(y) + 0.5f) * at.scale));
        for (int c = 0; c < 3; ++c) wrong += std::abs(want[c] - got[c]) > 1 ? 1 : 0;
      }
    }
    EXPECT_EQ(wrong, 0) << static_cast<int>(channel);
  }
  // The centre looks at the wall: 3 m - 0.1 m half thickness, and the wall's id.
  EXPECT_NEAR(img.depth[12 * 32 + 16], 2.9, 0.01);
  EXPECT_EQ(img.segmentation[12 * 32 + 16], s.obstacle_id(0));
  // A drone without a camera shows no inset.
  inset.draw(1);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(context);
}

TEST(Panel, ABackdropClearedByTheWindowLooksAsThePanelsOwnBackground) {
  // GIVEN the panel scene, and the panel drawn twice into a strip: over the window's old clear
  // colour with its own background, and over panel_backdrop() without it (as the window draws it)
  PanelScene ps(0.5);
  // References, not a structured binding: clang 14 (the sanitizer build) cannot capture one.
  Renderer& renderer = ps.renderer;
  PanelFrames& frames = ps.frames;
  ASSERT_TRUE(frames.ready());
  const auto frame = [&](bool cleared) {
    LoopState loop;
    loop.panel_backdrop_cleared = cleared;
    const std::array<float, 3> under = cleared ? panel_backdrop() : std::array<float, 3>{0.1f, 0.1f, 0.12f};
    return frames.frame(loop, [&] {
      renderer.bind_framebuffer();
      glClearColor(under[0], under[1], under[2], 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    });
  };
  const Image own = frame(false), backdrop = frame(true);
  // THEN the panel's strip is the same to the level, and the panel is in it
  const int x0 = 900 - static_cast<int>(panel_width(900));
  long differ = 0, text = 0;
  for (int y = 0; y < 600; ++y) {
    for (int x = x0; x < 900; ++x) {
      const std::uint8_t *a = own.at(x, y), *b = backdrop.at(x, y);
      for (int c = 0; c < 3; ++c) differ += a[c] != b[c];
      text += a[0] > 150;
    }
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(text, 1000) << "the panel's text is in the strip";
}

TEST(Panel, ThePlotsBackgroundDrawnAroundThePlotsGivesImGuisOwnPixels) {
  // GIVEN the panel scene in flight, its plots window over the 3D view, drawn twice: with ImGui's
  // background for the window, and with the background drawn only where the plots leave it
  PanelScene ps(1.5);
  const Scene& s = ps.s;
  Interaction& input = ps.input;
  Renderer& renderer = ps.renderer;
  PanelFrames& frames = ps.frames;
  const Session& session = ps.session;
  ASSERT_TRUE(frames.ready());
  const Snapshot snap = take_snapshot(session.world());
  const auto frame = [&](bool around) {
    LoopState loop;
    loop.plots_background_around = around;
    return frames.frame(loop, [&] { renderer.draw(snap, input.camera(snap), s.camera); });
  };
  const Image whole = frame(false), around = frame(true), view = renderer.render(snap, input.camera(snap), s.camera);
  // THEN every pixel is the same, and the plots window is there: over the view's lower left its
  // pixels differ from the bare view's, darkened by the background
  long differ = 0, covered = 0, darker = 0;
  for (int y = 0; y < 600; ++y) {
    for (int x = 0; x < 900; ++x) {
      const std::uint8_t *a = whole.at(x, y), *b = around.at(x, y), *v = view.at(x, y);
      for (int c = 0; c < 3; ++c) differ += a[c] != b[c];
      if (x < 300 && y > 300) {
        covered += a[0] != v[0] || a[1] != v[1] || a[2] != v[2];
        darker += a[0] + a[1] + a[2] + 90 < v[0] + v[1] + v[2];
      }
    }
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(covered, 30000) << "the plots window over the view's lower left";
  EXPECT_GT(darker, 20000);
}

TEST(Cli, GuiOverlayFramesShowThePanel) {
  test::TempDir dir("overlay");
  const std::string cmd = std::string(DRONESIM_BINARY) + " run " + test::source_path("tests/scenes/render_panel.yaml") +
                          " --duration 0.2 --fps 10 --size 800x500 --gui-overlay --frames " + dir.str() + "/f --out " + dir.str() +
                          "/o 2>/dev/null";
  ASSERT_EQ(shell(cmd), 0);
  const Image first = read_png(dir.str() + "/f/frame_000002.png");
  // The panel is the dark strip at the right: its pixels are much darker than sky or ground.
  long dark = 0;
  for (int y = 0; y < first.height; ++y) {
    for (int x = first.width - 300; x < first.width; ++x) dark += first.at(x, y)[0] < 70 ? 1 : 0;
  }
  EXPECT_GT(dark, 300L * first.height / 2);
}

TEST(RenderScale, FollowsTheFrameRateTowardsTheTarget) {
  // Under 0.9 of the target the scale falls with the square root of the shortfall (the cost
  // follows the pixel count), in 0.05 steps; over 1.5 of it, it climbs back by one step; never
  // under kMinScale nor over 1; a frame rate not yet measured changes nothing.
  const double target = LoopState::kTargetFps;
  EXPECT_DOUBLE_EQ(next_render_scale(1.0, target), 1.0);
  EXPECT_NEAR(next_render_scale(1.0, 0.64 * target), 0.8, 1e-12);  // sqrt(0.64) = 0.8
  EXPECT_NEAR(next_render_scale(0.8, 2.0 * target), 0.85, 1e-12);
  EXPECT_DOUBLE_EQ(next_render_scale(1.0, 2.0 * target), 1.0);
  EXPECT_DOUBLE_EQ(next_render_scale(0.6, 0.1 * target), LoopState::kMinScale);
  EXPECT_DOUBLE_EQ(next_render_scale(0.7, 0.0), 0.7);
  const double s = next_render_scale(1.0, 0.5 * target);
  EXPECT_NEAR(s / 0.05, std::round(s / 0.05), 1e-9);
}

TEST(Window, ScaledViewStillFillsTheWindow) {
  // --render-scale 0.5: the 3D view is drawn at half the resolution and scaled up to the window.
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  test::TempDir dir("window_scaled");
  const std::string shot = dir.str() + "/window.png";
  const std::string cmd = "timeout 300 xvfb-run -a -n 93 -s '-screen 0 1280x800x24' " + std::string(DRONESIM_BINARY) +
                          " gui --max-frames 20 --render-scale 0.5 --screenshot " + shot + " > " + dir.str() + "/log.txt 2>&1";
  ASSERT_EQ(shell(cmd), 0) << test::read_file(dir.str() + "/log.txt");
  const Image img = read_png(shot);
  ASSERT_EQ(img.width, 1280);
  // The view's sky at the top left and the ground along the bottom (right of the plots window)
  // are both drawn (not the window's dark clear colour): the half-size image reached the whole view.
  const auto brightness = [&](int x, int y) {
    const auto* p = img.at(x, y);
    return p[0] + p[1] + p[2];
  };
  EXPECT_GT(brightness(10, 10), 300);
  EXPECT_GT(brightness(500, 790), 300);
  EXPECT_GT(brightness(850, 790), 300);
  EXPECT_GT(not_blank(img), 0.3);
}

TEST(Window, SigintAndSigtermCompleteTheFiles) {
  // `gui --out DIR` handles both signals as `run` does: the window closes at the next frame,
  // telemetry.csv and summary.json are complete ("interrupted": true), no .tmp is left, and the
  // exit status is 128 + the signal.
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  int display = 95;
  for (const auto& [name, number] : {std::pair<const char*, int>{"INT", 2}, {"TERM", 15}}) {
    SCOPED_TRACE(name);
    test::TempDir dir(std::string("window_sig") + name);
    const std::string out = dir.str() + "/out";
    const std::string script =
        dir.write("go.sh", std::string(DRONESIM_BINARY) + " gui --out " + out + " > " + dir.str() +
                               "/log.txt 2>&1 &\npid=$!\nsleep 4\nkill -" + name + " $pid\nwait $pid\necho $? > " + dir.str() + "/rc\n");
    const std::string cmd = "timeout 300 xvfb-run -a -n " + std::to_string(display++) + " -s '-screen 0 1280x800x24' sh " + script;
    ASSERT_EQ(shell(cmd), 0);
    EXPECT_EQ(std::stoi(test::read_file(dir.str() + "/rc")), 128 + number) << test::read_file(dir.str() + "/log.txt");
    const std::string summary = test::read_file(out + "/summary.json");
    EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
    const std::string telemetry = test::read_file(out + "/telemetry.csv");
    EXPECT_EQ(telemetry.rfind("t,drone,", 0), 0u);
    EXPECT_GT(std::count(telemetry.begin(), telemetry.end(), '\n'), 100);  // rows, not only the header
    for (const auto& entry : std::filesystem::directory_iterator(out)) {
      EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
    }
  }
}

TEST(Window, KilledFromOutsideStillCompletesTheFiles) {
  // The window's X connection killed by another client (xdotool windowkill, as xkill): Xlib's
  // I/O error ends the process, but only after telemetry.csv and summary.json are complete
  // ("interrupted": true); before, an empty telemetry.csv.tmp was left.
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  ASSERT_TRUE(on_path("xdotool")) << "xdotool is missing (tools/setup.sh installs it)";
  test::TempDir dir("window_killed");
  const std::string out = dir.str() + "/out";
  const std::string script = dir.write("go.sh", std::string(DRONESIM_BINARY) + " gui --max-frames 100000 --out " + out + " > " + dir.str() +
                                                    "/log.txt 2>&1 &\npid=$!\nwid=$(xdotool search --sync --name dronesim)\n"
                                                    "sleep 2\nxdotool windowkill $wid\nwait $pid\necho $? > " +
                                                    dir.str() + "/rc\n");
  ASSERT_EQ(shell("timeout 300 xvfb-run -a -n 89 -s '-screen 0 1280x800x24' sh " + script), 0);
  const std::string log = test::read_file(dir.str() + "/log.txt");
  EXPECT_EQ(std::stoi(test::read_file(dir.str() + "/rc")), 1) << log;
  EXPECT_NE(log.find("display connection was lost"), std::string::npos) << log;
  const std::string summary = test::read_file(out + "/summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
  const std::string telemetry = test::read_file(out + "/telemetry.csv");
  EXPECT_GT(std::count(telemetry.begin(), telemetry.end(), '\n'), 100);
  for (const auto& entry : std::filesystem::directory_iterator(out)) EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
}

TEST(Panel, PlotsTakeEverySampleAtTheLogRateWithoutFrames) {
  // At 1 kHz physics and a 100 Hz log, one simulated second gives the plots 100 samples (101
  // with t = 0) whether or not a frame is drawn: one per frame aliased fast dynamics.
  const Scene s = load_scene(test::source_path("tests/scenes/render_panel.yaml"));
  Session session(s, SessionOptions{});
  Interaction input(session, 640, 480);
  Panel panel(input);
  session.add_listener(&panel);
  ASSERT_EQ(session.log_every(), std::lround(s.world.physics_hz / s.world.log_hz));
  session.step_until(1.0);
  const double expected = 1.0 * s.world.log_hz;
  EXPECT_GE(static_cast<double>(panel.plot_samples()), expected);
  EXPECT_LE(static_cast<double>(panel.plot_samples()), expected + 1.0);
}

TEST(Panel, APlottedTraceDropsOnlyPointsWithinItsToleranceOfTheLineDrawn) {
  struct P {
    float x, y;
  };
  // GIVEN a trace as the plots draw it, a point a pixel column: flat (hover), a smooth step
  // response, a one-column spike and sub-pixel noise
  std::vector<P> trace;
  for (int i = 0; i < 400; ++i) {
    const float x = static_cast<float>(i);
    float y = 50.0f;
    if (i >= 100) y -= 30.0f * (1.0f - std::exp(-(x - 100.0f) / 25.0f)) * std::cos((x - 100.0f) / 15.0f);
    if (i == 250) y -= 12.0f;
    if (i >= 300) y += 0.2f * std::sin(x * 1.7f);
    trace.push_back({x, y});
  }
  // WHEN it is simplified to a quarter pixel
  const float tol = 0.25f;
  const std::vector<P> kept = simplify_polyline(trace, tol);
  // THEN its ends are kept, the spike too, and every point left out is within the tolerance
  // of the line drawn (the segment of the kept points around it)
  ASSERT_GE(kept.size(), 2u);
  EXPECT_EQ(kept.front().x, 0.0f);
  EXPECT_EQ(kept.back().x, 399.0f);
  EXPECT_TRUE(std::any_of(kept.begin(), kept.end(), [](const P& p) { return p.x == 250.0f; })) << "the spike";
  std::size_t seg = 0;
  for (const P& p : trace) {
    while (seg + 1 < kept.size() && kept[seg + 1].x < p.x) ++seg;
    const std::size_t next = std::min(seg + 1, kept.size() - 1);
    EXPECT_LE(distance_to_segment(p, kept[seg], kept[next]), tol + 1e-4f) << p.x;
  }
  // AND the flat run is one segment: far fewer points to draw than columns
  EXPECT_LT(kept.size(), trace.size() / 3);
  EXPECT_EQ(std::count_if(kept.begin(), kept.end(), [](const P& p) { return p.x > 0.0f && p.x < 99.0f; }), 0) << "the flat run";
  // AND a straight trace keeps its ends only; fewer than three points are left as they are
  EXPECT_EQ(simplify_polyline(std::vector<P>{{0, 0}, {1, 1}, {2, 2}, {3, 3}}, tol).size(), 2u);
  EXPECT_EQ(simplify_polyline(std::vector<P>{{0, 0}, {5, 9}}, tol).size(), 2u);
}

TEST(Panel, WidthFollowsTheWindow) {
  EXPECT_FLOAT_EQ(panel_width(1280), 0.32f * 1280);
  EXPECT_FLOAT_EQ(panel_width(3000), Panel::kMaxWidth);
  EXPECT_FLOAT_EQ(panel_width(900), Panel::kMinWidth);
  EXPECT_FLOAT_EQ(panel_width(500), 250.0f);  // never more than half a small window
}

TEST(Window, HelpOverlayCameraLimitsAndNoShortcutsWhileTyping) {
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  ASSERT_TRUE(on_path("xdotool")) << "xdotool is missing (tools/setup.sh installs it)";
  test::TempDir dir("window_keys");
  const std::string rec = dir.str() + "/keys.jsonl", out = dir.str() + "/out";
  const std::string cmd = "timeout 300 xvfb-run -a -n 87 -s '-screen 0 1280x800x24' " + test::source_path("tests/gui_keys.sh") + " " +
                          DRONESIM_BINARY + " " + test::source_path("scenes/click_demo.yaml") + " " + rec + " " + out + " > " + dir.str() +
                          "/log.txt 2>&1";
  ASSERT_EQ(shell(cmd), 0) << test::read_file(dir.str() + "/log.txt");
  const std::string recording = test::read_file(rec);
  // The typed target reached the field (spaces and all) and was set ...
  EXPECT_NE(recording.find("\"field\":\"target\""), std::string::npos) << recording;
  EXPECT_NE(recording.find("[2.0,2.0,1.5]"), std::string::npos) << recording;
  // ... F1 reached the window twice; "a" and the spaces typed into the field fired no shortcut
  long f1 = 0;
  for (std::size_t at = 0; (at = recording.find("\"key\":\"f1\"", at)) != std::string::npos; ++at) ++f1;
  EXPECT_EQ(f1, 2) << recording;
  EXPECT_EQ(recording.find("\"key\":\"a\""), std::string::npos) << recording;
  EXPECT_EQ(recording.find("\"key\":\"space\""), std::string::npos) << recording;
  const auto mean = [](const Image& img, int x0, int y0, int x1, int y1) {
    double sum = 0;
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) sum += img.at(x, y)[0] + img.at(x, y)[1] + img.at(x, y)[2];
    }
    return sum / ((x1 - x0) * (y1 - y0));
  };
  // Screenshot 1: the help overlay darkens the view's top left (the sky there is bright)
  const Image help = read_png(out + "/screenshot-001.png");
  ASSERT_EQ(help.width, 1024);
  EXPECT_LT(mean(help, 20, 60, 400, 120), 250.0);
  // Screenshot 2: after dragging the eye towards the underside, the view's bottom is still
  // ground (bright), the top sky: the eye stayed above the ground
  const Image low = read_png(out + "/screenshot-002.png");
  EXPECT_GT(mean(low, 420, 600, 600, 630), 300.0);
  EXPECT_GT(mean(low, 420, 100, 600, 140), 400.0);
}

TEST(Window, RealTimeFigureIsSimulatedOverWallTime) {
  // 1000 drones asked for at 10x real time: frames of over 0.1 s, the simulation well below the
  // speed asked (about 1x here; the window alone reached 0.86x of real time at 1x, so 1x no longer
  // made the case). The panel's figure must agree with the session's own clock over the run
  // (simulated seconds over elapsed ones, printed at exit); with the old 0.1 s cap on a frame's
  // time it read the asked-for speed instead.
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  test::TempDir dir("window_rtf");
  const std::string cmd = "timeout 300 xvfb-run -a -n 97 -s '-screen 0 1280x800x24' " + std::string(DRONESIM_BINARY) + " gui " +
                          test::source_path("scenes/swarm_1000.yaml") + " --max-frames 30 --speed 10 > " + dir.str() + "/log.txt 2>&1";
  ASSERT_EQ(shell(cmd), 0) << test::read_file(dir.str() + "/log.txt");
  const std::string log = test::read_file(dir.str() + "/log.txt");
  double elapsed = 0, simulated = 0, panel = 0;
  const auto at = log.find("frames in ");
  ASSERT_NE(at, std::string::npos) << log;
  ASSERT_EQ(std::sscanf(log.c_str() + at, "frames in %lf s", &elapsed), 1) << log;
  const auto sim = log.find(" s simulated"), fig = log.find("real-time figure ");
  ASSERT_NE(sim, std::string::npos);
  ASSERT_NE(fig, std::string::npos);
  simulated = std::stod(log.substr(log.rfind(' ', sim - 1) + 1));
  panel = std::stod(log.substr(fig + 17));
  const double overall = simulated / elapsed;
  EXPECT_LT(overall, 8.0) << log;  // the case means something: slower than asked
  // Within 0.6x..1.6x of it: the panel measures the last frames, the overall figure includes the
  // start-up (under the sanitizers a frame takes 1.6 s and the two differ by 35 %); the capped
  // figure was 2.5x the overall one here, 16x under the sanitizers.
  EXPECT_GT(panel, 0.6 * overall) << log;
  EXPECT_LT(panel, 1.6 * overall) << log;
}

TEST(Window, RunsUnderXvfbAndItsScreenshotIsNotBlank) {
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  test::TempDir dir("window");
  const std::string shot = dir.str() + "/window.png";
  // Own display numbers per test (-n), so that two xvfb-runs started at once by ctest -j do not
  // race for the same one; timeout: a window that never comes up fails instead of hanging.
  const std::string cmd = "timeout 300 xvfb-run -a -n 91 -s '-screen 0 1280x800x24' " + std::string(DRONESIM_BINARY) +
                          " gui --max-frames 200 --screenshot " + shot + " > " + dir.str() + "/log.txt 2>&1";
  ASSERT_EQ(shell(cmd), 0) << test::read_file(dir.str() + "/log.txt");
  const Image img = read_png(shot);
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 800);
  EXPECT_GT(not_blank(img), 0.3);
  EXPECT_NE(test::read_file(dir.str() + "/log.txt").find("200 frames"), std::string::npos);
}

TEST(Window, APressAsTheCursorArrivesOverTheInsetIsTheInsetsNotTheViews) {
  // A press made in the same frame as the cursor reached the camera inset (ground behind it)
  // was decided with the last frame's hover: it reached the view as a click and moved the target.
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  ASSERT_TRUE(on_path("xdotool")) << "xdotool is missing (tools/setup.sh installs it)";
  test::TempDir dir("inset_click");
  const std::string rec = dir.str() + "/session.jsonl";
  const std::string cmd = "timeout 300 xvfb-run -a -n 99 -s '-screen 0 1280x800x24' " + test::source_path("tests/gui_inset_click.sh") +
                          " " + DRONESIM_BINARY + " " + test::source_path("scenes/fpv.yaml") + " " + rec + " " + dir.str() + "/live > " +
                          dir.str() + "/log.txt 2>&1";
  ASSERT_EQ(shell(cmd), 0) << test::read_file(dir.str() + "/log.txt");
  const std::string recording = test::read_file(rec);
  long clicks = 0;
  for (std::size_t at = 0; (at = recording.find("\"kind\":\"click\"", at)) != std::string::npos; ++at) ++clicks;
  EXPECT_EQ(clicks, 1) << recording;  // the one made in the open view
  EXPECT_NE(recording.find("\"pixel\":[600.0,450.0]"), std::string::npos) << recording;
  EXPECT_EQ(recording.find("\"pixel\":[160.0,300.0]"), std::string::npos) << recording;
}

TEST(Window, SessionRecordedWithSyntheticInputReplaysIdentically) {
  ASSERT_TRUE(on_path("xvfb-run")) << "xvfb-run is missing (tools/setup.sh installs xvfb)";
  ASSERT_TRUE(on_path("xdotool")) << "xdotool is missing (tools/setup.sh installs it)";
  test::TempDir dir("record");
  const std::string scene = test::source_path("scenes/click_demo.yaml");
  const std::string rec = dir.str() + "/session.jsonl";
  const std::string cmd = "timeout 300 xvfb-run -a -n 95 -s '-screen 0 1280x800x24' " + test::source_path("tests/gui_session.sh") + " " +
                          DRONESIM_BINARY + " " + scene + " " + rec + " " + dir.str() + "/live > " + dir.str() + "/log.txt 2>&1";
  ASSERT_EQ(shell(cmd), 0) << test::read_file(dir.str() + "/log.txt");
  const std::string recording = test::read_file(rec);
  // The person's clicks and keys are in it, with the camera each click was made with.
  long clicks = 0, keys = 0;
  for (std::size_t at = 0; (at = recording.find("\"kind\":\"click\"", at)) != std::string::npos; ++at) ++clicks;
  for (std::size_t at = 0; (at = recording.find("\"kind\":\"key\"", at)) != std::string::npos; ++at) ++keys;
  EXPECT_GE(clicks, 3) << recording;
  EXPECT_GE(keys, 2) << recording;
  ASSERT_EQ(shell(std::string(DRONESIM_BINARY) + " run " + scene + " --replay " + rec + " --out " + dir.str() + "/replay > /dev/null 2>&1"),
            0);
  const std::string live = test::read_file(dir.str() + "/live/telemetry.csv");
  EXPECT_GT(live.size(), 100000u);
  EXPECT_EQ(live, test::read_file(dir.str() + "/replay/telemetry.csv"));
  EXPECT_EQ(test::read_file(dir.str() + "/live/summary.json").substr(0, 40),
            test::read_file(dir.str() + "/replay/summary.json").substr(0, 40));
}
