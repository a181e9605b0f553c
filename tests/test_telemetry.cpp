// telemetry.csv as the writer's own thread writes it: every row what the world showed at the
// write, in order, across batches and a restart; an I/O error on that thread reaches the caller.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "engine/telemetry.hpp"
#include "engine/world.hpp"
#include "support.hpp"

using namespace dronesim;

namespace {

/// n seed_quads 2 m apart, each asked to move a little (every column changes).
Scene swarm(int n) {
  auto model = std::make_shared<const QuadrotorModel>(load_model(test::source_path("assets/drones/seed_quad.yaml")));
  Scene s;
  s.name = "telemetry";
  s.world.wind.velocity = {1.0, 0.5, 0.0};
  for (int i = 0; i < n; ++i) {
    DroneDesc d;
    d.name = "drone_" + std::to_string(i);
    d.model = model;
    d.init.p_W = {2.0 * (i % 40), 2.0 * (i / 40), 2.0};
    d.target = d.init.p_W + Eigen::Vector3d(0.3, -0.2, 0.1 * (i % 3));
    d.controller = model->controller;
    s.drones.push_back(std::move(d));
  }
  return s;
}

/// What one row must hold, taken from the world at the write on the caller's side.
std::vector<double> expected_row(const World& w, std::size_t i) {
  const DroneRuntime& d = w.drone(i);
  const ctrl::State s = d.quad->state();
  std::vector<double> v{w.time()};
  for (int k = 0; k < 3; ++k) v.push_back(s.p_W[k]);
  for (int k = 0; k < 3; ++k) v.push_back(s.v_W[k]);
  v.insert(v.end(), {s.q_WB.w(), s.q_WB.x(), s.q_WB.y(), s.q_WB.z()});
  for (int k = 0; k < 3; ++k) v.push_back(s.w_B[k]);
  for (int k = 0; k < 3; ++k) v.push_back(d.setpoint.p_W[k]);
  for (int k = 0; k < 4; ++k) v.push_back(d.quad->rotor_speeds()[k]);
  v.push_back(d.last_wrench.thrust);
  for (int k = 0; k < 3; ++k) v.push_back(d.last_wrench.torque_B[k]);
  v.push_back(d.controller->diagnostics().attitude_error(s.q_WB));
  v.push_back(d.last_saturated ? 1.0 : 0.0);
  v.push_back(d.crashed ? 1.0 : 0.0);
  for (int k = 0; k < 3; ++k) v.push_back(d.air_W[k]);
  return v;
}

}  // namespace

TEST(Telemetry, EveryRowIsWhatTheWorldShowedAtItsWriteInOrderAcrossBatchesAndARestart) {
  // GIVEN 1100 drones (more rows a write than the writer hands its thread at once)
  test::TempDir dir("telemetry_rows");
  const Scene scene = swarm(1100);
  World w(scene, 0);
  const std::string path = dir.str() + "/telemetry.csv";
  TelemetryWriter log(path);
  // WHEN rows are written, the run restarted, and rows written again, the world stepping between
  std::vector<std::pair<std::string, std::vector<double>>> expected;
  for (int k = 0; k < 3; ++k) {
    for (int s = 0; s < 7; ++s) w.step();
    log.write(w);
  }
  log.restart();
  for (int k = 0; k < 4; ++k) {
    for (int s = 0; s < 7; ++s) w.step();
    log.write(w);
    for (std::size_t i = 0; i < w.size(); ++i) expected.emplace_back(w.drone(i).desc->name, expected_row(w, i));
  }
  log.commit();
  // THEN the file is the header and the rows after the restart, each number read back exactly
  std::istringstream in(test::read_file(path));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line + "\n", TelemetryWriter::header());
  std::size_t row = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(row, expected.size()) << "more rows than written";
    std::istringstream cells(line);
    std::string cell;
    std::vector<std::string> fields;
    while (std::getline(cells, cell, ',')) fields.push_back(cell);
    const auto& [name, values] = expected[row];
    ASSERT_EQ(fields.size(), values.size() + 1) << "row " << row;
    EXPECT_EQ(fields[1], name) << "row " << row;
    for (std::size_t c = 0; c < values.size(); ++c) {
      const std::string& f = fields[c == 0 ? 0 : c + 1];
      ASSERT_EQ(std::strtod(f.c_str(), nullptr), values[c]) << "row " << row << ", column " << (c == 0 ? 0 : c + 1) << ": " << f;
    }
    ++row;
  }
  EXPECT_EQ(row, expected.size());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}

TEST(Telemetry, AWriteErrorOnTheWritersThreadIsThrownToTheCallerAndLeavesNoFile) {
  // GIVEN a telemetry file whose writes fail (its temporary is /dev/full)
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this system";
  test::TempDir dir("telemetry_full");
  const std::string path = dir.str() + "/telemetry.csv";
  std::filesystem::create_symlink("/dev/full", path + ".tmp");
  const Scene scene = swarm(200);
  World w(scene, 0);
  // WHEN more rows than the writer buffers are written, and the file committed
  bool thrown = false;
  try {
    TelemetryWriter log(path);
    for (int k = 0; k < 200; ++k) {
      w.step();
      log.write(w);
    }
    log.commit();
  } catch (const std::runtime_error& e) {
    // THEN the error reaches the caller, with the file's name and the reason
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("cannot write " + path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
  // AND no telemetry.csv looks complete
  EXPECT_FALSE(std::filesystem::exists(path));
}
