// dronesim benchmarks (Google Benchmark). Not part of the test run.
//   build/bench/dronesim_bench                      Google Benchmark's own output
//   build/bench/dronesim_bench --markdown           plus the README table (ratios from this run)
//   ... --markdown --benchmark_repetitions=3        the table from the medians (what README shows)
// Every case reports us per drone-step ("us_per_drone_step") and the real-time factor ("rtf").
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/gl_context.hpp"
#include "render/renderer.hpp"
#include <yaml-cpp/yaml.h>

#include "controllers/trajectory.hpp"
#include "engine/scene.hpp"
#include "engine/sensors.hpp"
#include "engine/session.hpp"
#include "render/onboard.hpp"
#include "engine/telemetry.hpp"
#include "engine/world.hpp"

#ifndef DRONESIM_SOURCE_ROOT
#define DRONESIM_SOURCE_ROOT "."
#endif

namespace {

using namespace dronesim;

std::shared_ptr<const QuadrotorModel> seed_model() {
  static auto m = std::make_shared<const QuadrotorModel>(load_model(std::string(DRONESIM_SOURCE_ROOT) + "/assets/drones/seed_quad.yaml"));
  return m;
}

/// N seed_quads on a grid 2 m apart (no contacts), hovering with the cascaded controller.
Scene swarm(int n, double physics_hz, double control_hz, double position_hz) {
  Scene s;
  s.name = "bench";
  s.world.physics_hz = physics_hz;
  const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  for (int i = 0; i < n; ++i) {
    DroneDesc d;
    d.name = "d" + std::to_string(i);
    d.model = seed_model();
    d.init.p_W = {2.0 * (i % side), 2.0 * (i / side), 2.0};
    d.target = d.init.p_W + Eigen::Vector3d(0.1, 0.0, 0.0);  // a small step keeps every loop busy
    d.controller = d.model->controller;
    d.controller.rate_hz = control_hz;
    d.controller.position_rate_hz = position_hz;
    s.drones.push_back(std::move(d));
  }
  return s;
}

/// us_per_drone_step: wall time / (drone-steps / 1e6); rtf: simulated seconds per wall second.
void report(benchmark::State& state, long drone_steps, double sim_seconds_per_iter) {
  state.counters["us_per_drone_step"] = benchmark::Counter(static_cast<double>(drone_steps) * static_cast<double>(state.iterations()) / 1e6,
                                                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rtf"] = benchmark::Counter(sim_seconds_per_iter * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// The floor: raw Bullet, N bare boxes (same shape, mass, inertia, ground), four forces each per step.
struct RawWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  // The same ground as the simulator's (a slab with its top at z = 0).
  btBoxShape ground_shape{btVector3(2000, 2000, 1)};
  std::unique_ptr<btRigidBody> ground;
  btBoxShape shape{btVector3(0.3, 0.3, 0.05)};
  std::vector<std::unique_ptr<btRigidBody>> bodies;

  explicit RawWorld(int n) {
    world.setGravity(btVector3(0, 0, -9.81));
    btRigidBody::btRigidBodyConstructionInfo ground_info(0, nullptr, &ground_shape);
    ground_info.m_startWorldTransform.setOrigin(btVector3(0, 0, -1));
    ground = std::make_unique<btRigidBody>(ground_info);
    world.addRigidBody(ground.get());
    const int side = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
    for (int i = 0; i < n; ++i) {
      btRigidBody::btRigidBodyConstructionInfo info(1.0, nullptr, &shape, btVector3(0.01, 0.01, 0.018));
      info.m_startWorldTransform.setOrigin(btVector3(2.0 * (i % side), 2.0 * (i / side), 2.0));
      bodies.push_back(std::make_unique<btRigidBody>(info));
      bodies.back()->setActivationState(DISABLE_DEACTIVATION);
      world.addRigidBody(bodies.back().get());
    }
  }
  ~RawWorld() {
    for (auto& b : bodies) world.removeRigidBody(b.get());
    world.removeRigidBody(ground.get());
  }
  void step() {
    static const btVector3 arms[4] = {{-0.25, 0, 0}, {0, -0.25, 0}, {0.25, 0, 0}, {0, 0.25, 0}};
    for (auto& b : bodies) {
      const btMatrix3x3& R = b->getWorldTransform().getBasis();
      const btVector3 up = R.getColumn(2) * 2.4525;
      for (const btVector3& a : arms) b->applyForce(up, R * a);
    }
    world.stepSimulation(1e-3, 0);
  }
};

void BM_RawBullet(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  RawWorld raw(n);
  const int steps = 100;
  for (auto _ : state) {
    for (int k = 0; k < steps; ++k) raw.step();
  }
  report(state, static_cast<long>(steps) * n, steps * 1e-3);
}

/// Full over floor, timed in alternating slices of 10 steps each so that the machine's drifts
/// in speed (shared, noisy hosts) fall on both alike.
/// With telemetry, a row per drone every 10th tick (100 Hz) goes to a file, as `dronesim run` writes it.
void full_over_raw(benchmark::State& state, bool downwash, bool telemetry) {
  const int n = static_cast<int>(state.range(0));
  RawWorld raw(n);
  Scene s = swarm(n, 1000, 500, 250);
  s.world.wind.velocity = {1.0, 0.0, 0.0};
  s.world.downwash.enabled = downwash;
  World full(s, 0);
  std::unique_ptr<TelemetryWriter> log;
  const std::string path = (std::filesystem::temp_directory_path() / "dronesim_bench_paired.csv").string();
  if (telemetry) log = std::make_unique<TelemetryWriter>(path);
  double t_raw = 0.0, t_full = 0.0;
  using clock = std::chrono::steady_clock;
  for (auto _ : state) {
    auto t0 = clock::now();
    for (int k = 0; k < 10; ++k) raw.step();
    auto t1 = clock::now();
    for (int k = 0; k < 10; ++k) full.step();
    if (log) log->write(full);
    auto t2 = clock::now();
    t_raw += std::chrono::duration<double>(t1 - t0).count();
    t_full += std::chrono::duration<double>(t2 - t1).count();
  }
  const double drone_steps = 10.0 * n * static_cast<double>(state.iterations());
  state.counters["raw_us"] = 1e6 * t_raw / drone_steps;
  state.counters["full_us"] = 1e6 * t_full / drone_steps;
  state.counters["ratio"] = t_full / t_raw;
  log.reset();
}

void BM_FullOverRaw(benchmark::State& state) { full_over_raw(state, false, false); }
/// The same with telemetry at 100 Hz (what `dronesim run` does).
void BM_FullOverRawTelemetry(benchmark::State& state) { full_over_raw(state, false, true); }
/// The same with downwash between the drones (its grid is searched for every drone, every step).
void BM_FullOverRawDownwash(benchmark::State& state) { full_over_raw(state, true, false); }

/// Would splitting one world into independent Bullet worlds pay on two cores (issue: contact
/// islands that cannot interact within a step, re-partitioned as drones move)? The best case of
/// it, with no re-partitioning and nothing crossing the cut: the swarm's two halves as two Worlds,
/// stepped tick by tick in lockstep on two threads (one barrier a tick, as a split world would
/// need to exchange its boundary), against the whole swarm as one World on one thread and the raw
/// Bullet floor, in alternating slices of 10 ticks.
void BM_SplitWorlds(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  RawWorld raw(n);
  Scene whole = swarm(n, 1000, 500, 250);
  Scene left = whole, right = whole;
  left.drones.assign(whole.drones.begin(), whole.drones.begin() + n / 2);
  right.drones.assign(whole.drones.begin() + n / 2, whole.drones.end());
  // Each World on one thread (the default splits the per-drone pass of a large one over two);
  // the caller's DRONESIM_THREADS, if any, is put back for the benchmarks after this one.
  const char* given = std::getenv("DRONESIM_THREADS");
  const std::string before = given ? given : "";
  setenv("DRONESIM_THREADS", "1", 1);
  World one(whole, 0), a(left, 0), b(right, 0);
  if (given) setenv("DRONESIM_THREADS", before.c_str(), 1);
  else unsetenv("DRONESIM_THREADS");
  ParallelFor pool(2);
  World* halves[2] = {&a, &b};
  double t_raw = 0.0, t_one = 0.0, t_split = 0.0;
  using clock = std::chrono::steady_clock;
  for (auto _ : state) {
    auto t0 = clock::now();
    for (int k = 0; k < 10; ++k) raw.step();
    auto t1 = clock::now();
    for (int k = 0; k < 10; ++k) one.step();
    auto t2 = clock::now();
    for (int k = 0; k < 10; ++k) {
      pool.run(2, [&](std::size_t begin, std::size_t end) {
        for (std::size_t h = begin; h < end; ++h) halves[h]->step();
      });
    }
    auto t3 = clock::now();
    t_raw += std::chrono::duration<double>(t1 - t0).count();
    t_one += std::chrono::duration<double>(t2 - t1).count();
    t_split += std::chrono::duration<double>(t3 - t2).count();
  }
  state.counters["one_over_raw"] = t_one / t_raw;
  state.counters["split_over_raw"] = t_split / t_raw;
  state.counters["one_over_split"] = t_one / t_split;
}

/// The full simulator: rotors, motor lag, drag, wind, cascaded control at its rates.
void full_sim(benchmark::State& state, double physics_hz, double control_hz, double position_hz, bool telemetry) {
  const int n = static_cast<int>(state.range(0));
  Scene s = swarm(n, physics_hz, control_hz, position_hz);
  s.world.wind.velocity = {1.0, 0.0, 0.0};
  World w(s, 0);
  std::unique_ptr<TelemetryWriter> log;
  const std::string path = (std::filesystem::temp_directory_path() / "dronesim_bench_telemetry.csv").string();
  if (telemetry) log = std::make_unique<TelemetryWriter>(path);
  const long log_every = std::lround(physics_hz / 100.0);
  const int steps = static_cast<int>(std::lround(0.1 * physics_hz));
  for (int k = 0; k < steps; ++k) w.step();  // warm up past the first transients
  for (auto _ : state) {
    for (int k = 0; k < steps; ++k) {
      w.step();
      if (log && w.tick() % log_every == 0) log->write(w);
    }
  }
  report(state, static_cast<long>(steps) * n, steps / physics_hz);
  log.reset();
  std::filesystem::remove(path + ".tmp");
}

void BM_Full(benchmark::State& state) { full_sim(state, 1000, 500, 250, false); }
void BM_FullTelemetry(benchmark::State& state) { full_sim(state, 1000, 500, 250, true); }
// gym-pybullet-drones' defaults: 240 Hz physics, 48 Hz control (here both loops at 48 Hz).
void BM_FullGymRates(benchmark::State& state) { full_sim(state, 240, 48, 48, false); }

/// The minimum-snap solve of one path against its waypoint count: linear (the system is banded).
void BM_MinSnapPath(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<Eigen::Vector3d> w;
  std::vector<double> times;
  for (int i = 0; i < n; ++i) {
    w.emplace_back(std::sin(0.37 * i), std::cos(0.21 * i), 1.0);
    times.push_back(0.5 * i);
  }
  for (auto _ : state) benchmark::DoNotOptimize(ctrl::make_path(w, times, 4));
  state.counters["s_per_waypoint"] = benchmark::Counter(static_cast<double>(n) * static_cast<double>(state.iterations()),
                                                        benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_LoadScene1000(benchmark::State& state) {
  const std::string path = (std::filesystem::temp_directory_path() / "dronesim_bench_scene.yaml").string();
  {
    std::ofstream out(path);
    out << "name: load\nduration: 1\ndrones:\n";
    for (int i = 0; i < 1000; ++i) {
      out << "  - {name: d" << i << ", model: " << DRONESIM_SOURCE_ROOT << "/assets/drones/seed_quad.yaml, position: [" << 2 * (i % 32)
          << ", " << 2 * (i / 32) << ", 2], controller: {type: cascaded, gains: {kp: [12, 12, 12]}}}\n";
    }
  }
  for (auto _ : state) benchmark::DoNotOptimize(load_scene(path));
  std::filesystem::remove(path);
}

void BM_Render640x480(benchmark::State& state) {
  static std::unique_ptr<HeadlessGl> gl;
  try {
    if (!gl) gl = std::make_unique<HeadlessGl>();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  const int n = static_cast<int>(state.range(0));
  Scene s = swarm(n, 1000, 500, 250);
  s.camera.position = {-6, -6, 8};
  s.camera.look_at = {std::sqrt(n), std::sqrt(n), 0};
  World w(s, 0);
  Renderer r(RenderOptions{640, 480}, default_mesh_dir());
  for (auto _ : state) benchmark::DoNotOptimize(r.render(w, s.camera));
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// One 16 x 360 lidar scan (5,760 rays, Bullet rayTest each) in scenes/forest.yaml (60 poles,
/// the ground) (arg 0) or scenes/room.yaml (walls, a table: every ray hits) (arg 1), on one
/// core; "ratio" is a scan's time over one physics step of the same world (its floor).
void BM_LidarScan(benchmark::State& state) {
  const Scene s = load_scene(std::string(DRONESIM_SOURCE_ROOT) + (state.range(0) ? "/scenes/room.yaml" : "/scenes/forest.yaml"));
  World w(s, 0);
  for (int k = 0; k < 500; ++k) w.step();  // airborne
  SensorSystem sensors(w, 0, "");
  // The physics step of this world, timed here for the ratio.
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 1000; ++k) w.step();
  const double step_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 1000.0;
  long long rays = 0;
  for (auto _ : state) {
    const long long before = sensors.rays_cast();
    sensors.sample(w, true);
    rays += sensors.rays_cast() - before;
  }
  state.counters["rays_per_s"] = benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
  state.counters["step_us"] = step_us;
}

/// N crazyflies hovering 1.5 m apart, each with a 64 x 48 RGB + depth camera at 48 Hz (no
/// shadows), one simulated second per iteration: the real-time factor with the cameras drawn
/// (one EGL context, llvmpipe here), and camera frames per wall second.
void BM_OnboardCamera(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::string text = "duration: 1\ndrones:\n";
  for (int i = 0; i < n; ++i) {
    text += "  - {name: d" + std::to_string(i) + ", model: crazyflie, position: [" + std::to_string(1.5 * (i % 10)) + ", " +
            std::to_string(1.5 * (i / 10)) +
            ", 1], sensors: [{type: camera, name: cam, size: [64, 48], rate_hz: 48, channels: [rgb, depth]}]}\n";
  }
  text += "obstacles: [{name: wall, shape: box, size: [0.2, 40, 4], position: [20, 0, 2]}]\n";
  const Scene s = load_scene(YAML::Load(text), std::string(DRONESIM_SOURCE_ROOT) + "/scenes/bench.yaml");
  OnboardCameras cams(s, {}, true);
  long frames = 0;
  for (auto _ : state) {
    Session session(s, SessionOptions{});
    cams.restart(session);  // frame 0 again for the new session
    session.add_observer(&cams);
    session.step_until(1.0);
    frames += 49L * n;  // t = 0 and 48 a second
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}

/// The same drones without cameras: the floor for the ratio.
void BM_OnboardCameraFloor(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::string text = "duration: 1\ndrones:\n";
  for (int i = 0; i < n; ++i) {
    text += "  - {name: d" + std::to_string(i) + ", model: crazyflie, position: [" + std::to_string(1.5 * (i % 10)) + ", " +
            std::to_string(1.5 * (i / 10)) + ", 1]}\n";
  }
  const Scene s = load_scene(YAML::Load(text), std::string(DRONESIM_SOURCE_ROOT) + "/scenes/bench.yaml");
  for (auto _ : state) {
    Session session(s, SessionOptions{});
    session.step_until(1.0);
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// Collects results for the Markdown table while the console reporter prints as usual.
class TableReporter : public benchmark::ConsoleReporter {
 public:
  struct Row {
    double us = 0, rtf = 0, fps = 0, ms = 0, raw_us = 0, full_us = 0, ratio = 0;
  };
  std::map<std::string, Row> rows;
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      // With --benchmark_repetitions the table takes the median.
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      Row row;
      const auto get = [&](const char* k) { return r.counters.count(k) ? static_cast<double>(r.counters.at(k)) : 0.0; };
      row.us = get("us_per_drone_step");
      row.rtf = get("rtf");
      row.fps = get("fps");
      row.raw_us = get("raw_us");
      row.full_us = get("full_us");
      row.ratio = get("ratio");
      row.ms = r.GetAdjustedRealTime() * (r.time_unit == benchmark::kMillisecond   ? 1.0
                                          : r.time_unit == benchmark::kMicrosecond ? 1e-3
                                                                                   : 1e-6);
      rows[r.run_name.str()] = row;
    }
  }
};

}  // namespace

BENCHMARK(BM_RawBullet)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullOverRaw)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullOverRawTelemetry)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullOverRawDownwash)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SplitWorlds)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Full)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullTelemetry)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FullGymRates)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MinSnapPath)->Arg(100)->Arg(1000)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadScene1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render640x480)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LidarScan)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OnboardCamera)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OnboardCameraFloor)->Arg(1)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime();

int main(int argc, char** argv) {
  bool markdown = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--markdown") == 0) markdown = true;
    else args.push_back(argv[i]);
  }
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  TableReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  if (!markdown) return 0;
  const auto& R = reporter.rows;
  const auto at = [&](const std::string& k) { return R.count(k) ? R.at(k) : TableReporter::Row{}; };
  std::printf(
      "\n| drones | raw Bullet µs/drone-step | full µs/drone-step | full / raw (paired) | with telemetry: full / raw (paired) | full RTF | "
      "with telemetry µs/drone-step | gym rates (240/48 Hz) RTF |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (int n_drones : {1, 10, 100, 1000, 10000}) {
    const std::string a = "/" + std::to_string(n_drones) + "/real_time";
    const auto pair = at("BM_FullOverRaw" + a), pair_tel = at("BM_FullOverRawTelemetry" + a), full = at("BM_Full" + a),
               tel = at("BM_FullTelemetry" + a), gym = at("BM_FullGymRates" + a);
    const auto cell = [](double v, const char* fmt) {
      char buf[32];
      if (v <= 0) return std::string("—");
      std::snprintf(buf, sizeof buf, fmt, v);
      return std::string(buf);
    };
    std::printf("| %d | %s | %s | %s | %s | %s | %s | %s |\n", n_drones, cell(pair.raw_us, "%.3f").c_str(), cell(pair.full_us, "%.3f").c_str(),
                cell(pair.ratio, "%.2f").c_str(), cell(pair_tel.ratio, "%.2f").c_str(), cell(full.rtf, "%.1f").c_str(), cell(tel.us, "%.3f").c_str(),
                cell(gym.rtf, "%.0f").c_str());
  }
  for (int n_drones : {100, 1000}) {
    const std::string a = "/" + std::to_string(n_drones) + "/real_time";
    std::printf("\nFull / raw with downwash, %d drones: %.2f (without: %.2f)", n_drones, at("BM_FullOverRawDownwash" + a).ratio,
                at("BM_FullOverRaw" + a).ratio);
  }
  std::printf("\nScene loading, 1000 drones: %.1f ms\n", at("BM_LoadScene1000/real_time").ms);
  std::printf("Off-screen rendering 640x480: ");
  for (int n_drones : {1, 10, 100}) {
    std::printf("%d drones %.1f fps%s", n_drones, at("BM_Render640x480/" + std::to_string(n_drones) + "/real_time").fps,
                n_drones == 100 ? "\n" : ", ");
  }
  return 0;
}
