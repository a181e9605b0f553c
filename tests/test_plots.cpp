// plots.png: the samples behind it are the run's own (checked against telemetry.csv), memory is
// bounded however long the run, swarms plot aggregates, and `run` draws it or, with --no-plots,
// leaves none behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/plots.hpp"
#include "engine/session.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

/// The rows of the script's inline data block.
std::vector<std::vector<double>> data_rows(const std::string& script) {
  std::vector<std::vector<double>> rows;
  const std::size_t begin = script.find("$d << EOD\n");
  const std::size_t end = script.find("\nEOD\n");
  EXPECT_NE(begin, std::string::npos);
  EXPECT_NE(end, std::string::npos);
  std::istringstream in(script.substr(begin + 10, end - begin - 9));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::vector<double> row;
    std::string f;
    while (fields >> f) row.push_back(f == "NaN" ? std::nan("") : std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

Scene scene_of(test::TempDir& dir, const std::string& drones, double log_hz = 100) {
  return load_scene(dir.write("s.yaml", "name: plots\nduration: 2\nworld: {physics_hz: 500, log_hz: " + std::to_string(log_hz) +
                                            "}\ndrones:\n" + drones));
}

bool is_png(const std::string& path) {
  const std::string bytes = test::read_file(path);
  return bytes.size() > 1000 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

}  // namespace

TEST(Plots, TheSessionDrawsAPngThroughATemporaryName) {
  test::TempDir dir("plots_session");
  const Scene s = scene_of(dir, "  - {name: a, model: seed_quad, position: [0, 0, 1], target: [1, 0, 1.5]}\n");
  Session session(s, {});
  session.step_until(1.0);
  const std::string path = dir.str() + "/p.png";
  ASSERT_EQ(session.write_plots(path), "");
  EXPECT_TRUE(is_png(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  EXPECT_FALSE(std::filesystem::exists(dir.str() + "/.p.png.gp.tmp"));
  // A folder that cannot be written: the reason, and nothing drawn.
  EXPECT_NE(session.write_plots(dir.str() + "/no/such/dir/p.png"), "");
}

TEST(Plots, TheRecorderKeepsEverySampleOfAShortRunAndTheirValues) {
  test::TempDir dir("plots_values");
  const Scene s = scene_of(dir,
                           "  - {name: a, model: seed_quad, position: [0, 0, 1], target: [1, 0, 1.5]}\n"
                           "  - {name: b, model: crazyflie, position: [2, 0, 1], target: [2, 1, 1]}\n");
  World world(s, 0);
  PlotRecorder plots;
  std::vector<std::vector<double>> truth;
  for (int k = 0; k <= 100; ++k) {
    if (k) for (int i = 0; i < 5; ++i) world.step();
    plots.add(world, 1.0);
    truth.push_back({world.time(), world.drone(0).quad->state().p_W.x(), world.drone(1).setpoint.p_W.z(),
                     world.drone(1).quad->rotor_speeds()[2]});
  }
  const std::vector<std::vector<double>> rows = data_rows(plots.script(world, "t", "x.png"));
  ASSERT_EQ(rows.size(), truth.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    ASSERT_EQ(rows[r].size(), 1u + 2 * 13);
    EXPECT_EQ(rows[r][0], truth[r][0]);        // t
    EXPECT_EQ(rows[r][1], truth[r][1]);        // a: x
    EXPECT_EQ(rows[r][1 + 13 + 5], truth[r][2]);  // b: z_ref
    EXPECT_EQ(rows[r][1 + 13 + 10], truth[r][3]);  // b: w3
  }
  // a's x moves towards its target: the curve is the flight, not a constant.
  EXPECT_GT(rows.back()[1], 0.5);
  // The rotor band is the models' range.
  EXPECT_NE(plots.script(world, "t", "x.png").find("[w_min, w_max] = [0, 2500] (all models)"), std::string::npos);
}

TEST(Plots, ALongRunKeepsABoundedEvenlySpacedSample) {
  test::TempDir dir("plots_bounded");
  const Scene s = scene_of(dir, "  - {name: a, model: seed_quad, position: [0, 0, 1]}\n");
  World world(s, 0);
  PlotRecorder plots;
  const long offered = 9 * static_cast<long>(PlotRecorder::kMaxSamples) + 17;
  for (long k = 0; k < offered; ++k) {
    world.step();
    plots.add(world, 1.0);
  }
  EXPECT_GE(plots.samples(), PlotRecorder::kMaxSamples);
  EXPECT_LT(plots.samples(), 2 * PlotRecorder::kMaxSamples);
  const std::vector<std::vector<double>> rows = data_rows(plots.script(world, "t", "x.png"));
  ASSERT_EQ(rows.size(), plots.samples());
  // First sample at the first tick, then a power-of-two stride: 8 ticks here (9 kMax offered).
  const double dt = world.dt();
  EXPECT_DOUBLE_EQ(rows[0][0], dt);
  for (std::size_t r = 1; r < rows.size(); ++r) ASSERT_NEAR(rows[r][0] - rows[r - 1][0], 8 * dt, 1e-9) << r;
  plots.clear();
  EXPECT_EQ(plots.samples(), 0u);
}

TEST(Plots, ASwarmPlotsItsAggregates) {
  test::TempDir dir("plots_swarm");
  std::string drones;
  for (int i = 0; i < 12; ++i) {
    drones += "  - {name: d" + std::to_string(i) + ", model: crazyflie, position: [" + std::to_string(i) + ", 0, 1], target: [" +
              std::to_string(i) + ", 0, " + (i == 3 ? "1.5" : "1") + "]}\n";
  }
  const Scene s = scene_of(dir, drones);
  World world(s, 0);
  PlotRecorder plots;
  plots.add(world, 0.75);
  const std::vector<std::vector<double>> rows = data_rows(plots.script(world, "t", "x.png"));
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_EQ(rows[0].size(), 8u);  // t, worst, median, closest, crashed, rotor lo, median, hi
  EXPECT_NEAR(rows[0][1], 0.5, 1e-12);  // d3 is 0.5 m below its target
  EXPECT_EQ(rows[0][2], 0.0);           // the rest are on theirs
  EXPECT_EQ(rows[0][3], 0.75);
  EXPECT_EQ(rows[0][4], 0.0);
  const std::string script = plots.script(world, "t", "x.png");
  EXPECT_NE(script.find("drones crashed (of 12)"), std::string::npos);
  EXPECT_EQ(script.find("position x"), std::string::npos);
}

TEST(Plots, TitlesAreQuotedForGnuplot) {
  EXPECT_EQ(gnuplot_string("a \"b\" \\c\nd"), "\"a \\\"b\\\" \\\\c\\nd\"");
}
