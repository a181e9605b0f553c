// URDF models (drones/urdf.hpp): gym-pybullet-drones' cf2x values give the hover speed, mixer and
// mass of a hand computation; a RotorS-style file composes its links' inertia; bad files are one
// line at the element; a URDF model flies in a scene and through `dronesim analyze`.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "config/yaml_map.hpp"
#include "drones/model.hpp"
#include "engine/runner.hpp"
#include "engine/scene.hpp"
#include "engine/snapshot.hpp"
#include "render/render_list.hpp"
#include <filesystem>
#include "support.hpp"

using namespace dronesim;

namespace {

/// gym-pybullet-drones' cf2x.urdf as published (../shared/reference/vehicle-parameters.md).
std::string cf2x(const std::string& properties = "arm=\"0.0397\" kf=\"3.16e-10\" km=\"7.94e-12\" thrust2weight=\"2.25\" "
                                                 "prop_radius=\"2.31348e-2\" drag_coeff_xy=\"9.1785e-7\" drag_coeff_z=\"10.311e-7\"",
                 bool prop_links = true) {
  std::string s = "<?xml version=\"1.0\" ?>\n<robot name=\"cf2\">\n  <properties " + properties +
                  "/>\n"
                  "  <link name=\"base_link\">\n"
                  "    <inertial><origin rpy=\"0 0 0\" xyz=\"0 0 0\"/><mass value=\"0.027\"/>\n"
                  "      <inertia ixx=\"1.4e-5\" ixy=\"0.0\" ixz=\"0.0\" iyy=\"1.4e-5\" iyz=\"0.0\" izz=\"2.17e-5\"/></inertial>\n"
                  "    <collision><geometry><cylinder radius=\".06\" length=\".025\"/></geometry></collision>\n"
                  "  </link>\n";
  if (prop_links) {
    const char* xy[4] = {"0.028 0.028", "-0.028 0.028", "-0.028 -0.028", "0.028 -0.028"};
    for (int i = 0; i < 4; ++i) {
      const std::string n = std::to_string(i);
      s += "  <link name=\"prop" + n + "_link\"><inertial><origin xyz=\"" + xy[i] +
           " 0\"/><mass value=\"0\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>\n"
           "  <joint name=\"prop" + n + "_joint\" type=\"fixed\"><parent link=\"base_link\"/><child link=\"prop" + n +
           "_link\"/></joint>\n";
    }
  }
  return s + "</robot>\n";
}

/// A RotorS-style quadrotor: a 0.5 kg body and four 10 g rotors on continuous joints, with the
/// gazebo motor-model plugins its xacro expands to.
std::string rotors_style(int plugins = 4, const std::string& body_inertia = "ixx=\"2e-3\" ixy=\"0\" ixz=\"0\" iyy=\"3e-3\" iyz=\"0\" izz=\"4e-3\"") {
  std::string s = "<robot name=\"hex\">\n  <link name=\"base_link\"><inertial><mass value=\"0.5\"/><inertia " + body_inertia +
                  "/></inertial>\n    <collision><geometry><box size=\"0.2 0.2 0.06\"/></geometry></collision></link>\n";
  const char* xyz[4] = {"0.15 0 0.02", "0 0.15 0.02", "-0.15 0 0.02", "0 -0.15 0.02"};
  const char* dir[4] = {"ccw", "cw", "ccw", "cw"};
  for (int i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i);
    s += "  <link name=\"rotor_" + n +
         "\"><inertial><mass value=\"0.01\"/><inertia ixx=\"1e-6\" ixy=\"0\" ixz=\"0\" iyy=\"2e-5\" iyz=\"0\" izz=\"2e-5\"/></inertial>"
         "<collision><geometry><cylinder radius=\"0.06\" length=\"0.005\"/></geometry></collision></link>\n"
         "  <joint name=\"rotor_" + n + "_joint\" type=\"continuous\"><origin xyz=\"" + xyz[i] +
         "\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/><parent link=\"base_link\"/><child link=\"rotor_" + n + "\"/></joint>\n";
    if (i < plugins) {
      s += "  <gazebo><plugin name=\"m" + n + "\" filename=\"librotors_gazebo_motor_model.so\"><jointName>rotor_" + n +
           "_joint</jointName><turningDirection>" + dir[i] + "</turningDirection><timeConstantUp>0.0125</timeConstantUp>"
           "<timeConstantDown>0.025</timeConstantDown><maxRotVelocity>838</maxRotVelocity><motorConstant>8.54858e-06</motorConstant>"
           "<momentConstant>0.016</momentConstant><motorNumber>" + n + "</motorNumber></plugin></gazebo>\n";
    }
  }
  return s + "</robot>\n";
}

std::string error_of(const std::string& path) {
  try {
    (void)load_model(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Urdf, GymPybulletDronesCf2xGivesTheHandComputedHoverMixerAndMass) {
  test::TempDir dir("urdf_cf2x");
  const QuadrotorModel q = load_model(dir.write("cf2x.urdf", cf2x()));
  EXPECT_EQ(q.name, "cf2x");
  EXPECT_DOUBLE_EQ(q.mass, 0.027);
  EXPECT_DOUBLE_EQ(q.inertia.x(), 1.4e-5);
  EXPECT_DOUBLE_EQ(q.inertia.y(), 1.4e-5);
  EXPECT_DOUBLE_EQ(q.inertia.z(), 2.17e-5);
  // By hand, gym-pybullet-drones' own way: HOVER_RPM = sqrt(g m / (4 kf)) in rpm, then to rad/s.
  const double g = 9.81, kf = 3.16e-10, km = 7.94e-12;
  const double hover_rpm = std::sqrt(g * 0.027 / (4 * kf));
  EXPECT_NEAR(hover_rpm, 14475.8, 0.1);
  EXPECT_NEAR(q.hover_speed(g), hover_rpm * 2 * std::numbers::pi / 60, 1e-9 * hover_rpm);
  // MAX_RPM = sqrt(thrust2weight g m / (4 kf)) = 1.5 hover.
  EXPECT_NEAR(q.w_max, 1.5 * q.hover_speed(g), 1e-9 * q.w_max);
  // The mixer against gym-pybullet-drones' "x" torques (BaseAviary._dynamics), for rotor
  // speeds in rpm: f = kf rpm^2, x_torque = (f0 + f1 - f2 - f3) L / sqrt 2,
  // y_torque = (-f0 + f1 + f2 - f3) L / sqrt 2, z_torque = -k0 + k1 - k2 + k3 with k = km rpm^2.
  const double rpm[4] = {14000, 14500, 15000, 13800};
  double f[4], k[4];
  Eigen::Vector4d u;
  for (int i = 0; i < 4; ++i) {
    f[i] = kf * rpm[i] * rpm[i];
    k[i] = km * rpm[i] * rpm[i];
    const double w = rpm[i] * 2 * std::numbers::pi / 60;
    u[i] = w * w;
  }
  const Eigen::Vector4d wrench = q.mixer().matrix() * u;
  const double L = 0.028 * std::numbers::sqrt2;  // the prop links' distance (0.0396 m, the arm)
  EXPECT_NEAR(wrench[0], f[0] + f[1] + f[2] + f[3], 1e-12);
  EXPECT_NEAR(wrench[1], (f[0] + f[1] - f[2] - f[3]) * L / std::numbers::sqrt2, 1e-12);
  EXPECT_NEAR(wrench[2], (-f[0] + f[1] + f[2] - f[3]) * L / std::numbers::sqrt2, 1e-12);
  EXPECT_NEAR(wrench[3], -k[0] + k[1] - k[2] + k[3], 1e-14);
  EXPECT_DOUBLE_EQ(q.prop_radius, 2.31348e-2);
  EXPECT_TRUE(q.ground_effect);
  EXPECT_EQ(q.drag_rotor, Eigen::Vector3d(9.1785e-7, 9.1785e-7, 10.311e-7));
  EXPECT_EQ(q.collision_half_extents, Eigen::Vector3d(0.06, 0.06, 0.0125));
  EXPECT_EQ(q.motor_tau, 0.0);
  // The gains are the Crazyflie's per unit mass and inertia.
  const QuadrotorModel cf = load_model(test::source_path("assets/drones/crazyflie.yaml"));
  EXPECT_NEAR(q.controller.position.kp.x() / q.mass, cf.controller.position.kp.x() / cf.mass, 1e-12);
  EXPECT_NEAR(q.controller.attitude_gains.k_R.z() / q.inertia.z(), cf.controller.attitude_gains.k_R.z() / cf.inertia.z(), 1e-9);
}

TEST(Urdf, WithoutPropLinksTheRotorsComeFromTheArmInTheXOrPlusLayout) {
  test::TempDir dir("urdf_layout");
  const std::string props = "arm=\"0.0397\" kf=\"3.16e-10\" km=\"7.94e-12\" thrust2weight=\"2.25\"";
  const QuadrotorModel x = load_model(dir.write("cf2x.urdf", cf2x(props, false)));
  const double a = 0.0397 / std::numbers::sqrt2;
  EXPECT_NEAR(x.rotor_positions(0, 0), a, 1e-15);
  EXPECT_NEAR(x.rotor_positions(1, 0), a, 1e-15);
  EXPECT_NEAR(x.rotor_positions(0, 2), -a, 1e-15);
  // cf2p.urdf is the "+" layout (as is layout="+"): rotor 1 on +y, rotor 3 on -y.
  const QuadrotorModel p = load_model(dir.write("cf2p.urdf", cf2x(props, false)));
  EXPECT_NEAR(p.rotor_positions(0, 0), 0.0397, 1e-15);
  EXPECT_NEAR(p.rotor_positions(1, 1), 0.0397, 1e-15);
  EXPECT_NEAR(p.rotor_positions(1, 3), -0.0397, 1e-15);
  const QuadrotorModel plus = load_model(dir.write("mine.urdf", cf2x(props + " layout=\"+\"", false)));
  EXPECT_EQ(plus.rotor_positions, p.rotor_positions);
  // No prop_radius: no ground effect, and a propeller that fits the arm.
  EXPECT_FALSE(x.ground_effect);
  EXPECT_LE(x.prop_radius, x.arm_length());
}

TEST(Urdf, RotorsStyleMotorPluginsAndLinksComposeAboutTheCentreOfMass) {
  test::TempDir dir("urdf_rotors");
  const QuadrotorModel q = load_model(dir.write("quad.urdf", rotors_style()));
  EXPECT_DOUBLE_EQ(q.mass, 0.54);
  // Centre of mass 0.04 kg * 0.02 m / 0.54 kg above the body's origin; rotors relative to it.
  const double zc = 0.04 * 0.02 / 0.54;
  EXPECT_NEAR(q.rotor_positions(2, 0), 0.02 - zc, 1e-15);
  EXPECT_NEAR(q.rotor_positions(0, 0), 0.15, 1e-15);
  // Parallel axes: Izz = 4e-3 + 4 * 2e-5 + 4 * 0.01 * 0.15^2.
  EXPECT_NEAR(q.inertia.z(), 4e-3 + 4 * 2e-5 + 4 * 0.01 * 0.0225, 1e-15);
  // Ixx: the body's, the four rotors' own, the two rotors on y at 0.15 m, all four at dz above
  // the centre, and the body's 0.5 kg at zc below it.
  const double dz = 0.02 - zc;
  EXPECT_NEAR(q.inertia.x(), 2e-3 + 4 * 1e-6 + 2 * 0.01 * 0.0225 + 4 * 0.01 * dz * dz + 0.5 * zc * zc, 1e-15);
  EXPECT_DOUBLE_EQ(q.c_f, 8.54858e-06);
  EXPECT_DOUBLE_EQ(q.c_d, 0.016 * 8.54858e-06);
  EXPECT_DOUBLE_EQ(q.w_max, 838.0);
  EXPECT_NEAR(q.motor_tau, 0.01875, 1e-15);  // the mean of 12.5 ms up and 25 ms down
  EXPECT_DOUBLE_EQ(q.rotor_inertia, 2e-5);
  EXPECT_EQ(q.spins, Eigen::Vector4d(-1, 1, -1, 1));  // ccw: the body turns the other way
  EXPECT_EQ(q.collision_half_extents, Eigen::Vector3d(0.1, 0.1, 0.03));
  EXPECT_DOUBLE_EQ(q.prop_radius, 0.06);
}

TEST(Urdf, BadFilesAreOneLineAtTheElement) {
  test::TempDir dir("urdf_bad");
  const std::string good = cf2x();
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  // Not XML: TinyXML's row and column.
  EXPECT_EQ(error_of(dir.write("a.urdf", "<robot>\n  <link name=\"x\">\n</robot>\n")).rfind(dir.str() + "/a.urdf:", 0), 0u);
  EXPECT_NE(error_of(dir.write("a.urdf", "<robot>\n  <link name=\"x\">\n</robot>\n")).find(": urdf: "), std::string::npos);
  // A property that is not a number: at the <properties> element, line 3.
  EXPECT_EQ(error_of(dir.write("b.urdf", replaced("kf=\"3.16e-10\"", "kf=\"fast\""))),
            dir.str() + "/b.urdf:3:3: properties.kf: not a number: 'fast'");
  EXPECT_NE(error_of(dir.write("c.urdf", replaced("thrust2weight=\"2.25\"", "thrust2weight=\"0.9\""))).find("properties.thrust2weight: must exceed 1"),
            std::string::npos);
  EXPECT_NE(error_of(dir.write("d.urdf", replaced("kf=\"3.16e-10\" ", ""))).find("properties.kf: required value is missing"), std::string::npos);
  // The checks every model passes: the rotors on one line give a singular mixer.
  std::string line = good;
  for (const char* from : {"0.028 0.028 0", "-0.028 0.028 0", "-0.028 -0.028 0", "0.028 -0.028 0"}) {
    line.replace(line.find(std::string("\"") + from), std::string(from).size() + 1, "\"0 0.028 0");
  }
  EXPECT_NE(error_of(dir.write("e.urdf", line)).find("rotors: rotor layout gives a singular"), std::string::npos);
  // urdfdom's own refusal (a joint to a link that does not exist), in one line, ours.
  EXPECT_NE(error_of(dir.write("f.urdf", replaced("<child link=\"prop3_link\"/>", "<child link=\"nowhere\"/>"))).find("urdf: urdfdom refused it: "),
            std::string::npos);
  // RotorS style: three plugins; a body whose axes are not principal.
  EXPECT_NE(error_of(dir.write("g.urdf", rotors_style(3))).find("rotors: found 3 motor plugins; a quadrotor has 4"), std::string::npos);
  EXPECT_NE(error_of(dir.write("h.urdf", rotors_style(4, "ixx=\"2e-3\" ixy=\"5e-4\" ixz=\"0\" iyy=\"3e-3\" iyz=\"0\" izz=\"4e-3\"")))
                .find("inertia: products of inertia up to"),
            std::string::npos);
  // Neither convention.
  EXPECT_NE(error_of(dir.write("i.urdf", "<robot name=\"r\"><link name=\"b\"><inertial><mass value=\"1\"/>"
                                         "<inertia ixx=\"1e-2\" ixy=\"0\" ixz=\"0\" iyy=\"1e-2\" iyz=\"0\" izz=\"2e-2\"/></inertial></link></robot>"))
                .find("rotors: neither gym-pybullet-drones' <properties> nor RotorS' motor-model plugins"),
            std::string::npos);
  EXPECT_NE(error_of(dir.str() + "/missing.urdf").find("cannot read the file"), std::string::npos);
}

TEST(Urdf, AUrdfModelFliesInTheLessonScene) {
  test::TempDir dir("urdf_fly");
  const Scene s = load_scene(test::source_path("scenes/urdf_cf2x.yaml"));
  ASSERT_EQ(s.drones[0].model->file, test::source_path("assets/drones/cf2x.urdf"));
  const RunSummary r = run_scene(s, {});
  ASSERT_EQ(r.drones.size(), 2u);
  for (const DroneSummary& d : r.drones) {
    EXPECT_FALSE(d.crashed) << d.name;
    EXPECT_LT(d.tracking.final_error, 0.01) << d.name;
  }
  // A scene next to its own URDF finds it by path.
  dir.write("my.urdf", cf2x());
  const Scene own = load_scene(dir.write("s.yaml", "name: s\nduration: 1\ndrones:\n  - {name: a, model: my.urdf, position: [0, 0, 1]}\n"));
  EXPECT_EQ(own.drones[0].model->name, "my");
}

TEST(Urdf, VisualMeshesAreLoadedAndDrawnInPlaceOfTheBuiltInAirframe) {
  test::TempDir dir("urdf_visual");
  // A visual mesh beside the URDF (relative), raised 1 cm and scaled, in the material's colour.
  std::filesystem::copy_file(test::source_path("assets/meshes/body.obj"), dir.str() + "/hull.obj");
  std::string urdf = cf2x();
  urdf.replace(urdf.find("    <collision>"), 0,
               "    <visual><origin xyz=\"0 0 0.01\" rpy=\"0 0 0\"/><geometry><mesh filename=\"hull.obj\" scale=\"0.05 0.05 0.02\"/>"
               "</geometry><material name=\"grey\"><color rgba=\"0.5 0.5 0.5 1\"/></material></visual>\n");
  dir.write("hull.urdf", urdf);
  const QuadrotorModel q = load_model(dir.str() + "/hull.urdf");
  ASSERT_EQ(q.visuals.size(), 1u);
  EXPECT_EQ(q.visuals[0].file, dir.str() + "/hull.obj");
  EXPECT_EQ(q.visuals[0].scale, Eigen::Vector3d(0.05, 0.05, 0.02));
  EXPECT_NEAR(q.visuals[0].pose.translation().z(), 0.01, 1e-15);
  EXPECT_TRUE(q.visuals[0].coloured);

  const Scene s = load_scene(dir.write("s.yaml", "name: s\nduration: 1\ndrones:\n"
                                                 "  - {name: a, model: hull.urdf, position: [0, 0, 1]}\n"
                                                 "  - {name: b, model: crazyflie, position: [0.5, 0, 1]}\n"));
  World world(s, 0);
  const Snapshot snap = take_snapshot(world);
  const RenderList list =
      build_render_list(snap, Camera(Eigen::Vector3d(-1, 0, 1), Eigen::Vector3d(0, 0, 1), 55.0, 640, 480), CameraDesc{}, RenderListOptions{});
  // The URDF drone: its mesh at its pose (no built-in hub or propellers); the Crazyflie: the built-in.
  ASSERT_EQ(list.meshes.size(), 1u);
  EXPECT_EQ(list.meshes[0].mesh->file, dir.str() + "/hull.obj");
  const Instance& it = list.meshes[0].instance;
  EXPECT_NEAR(it.model[14], 1.0f + 0.01f, 1e-6f);  // z: the drone's, plus the visual's origin
  EXPECT_NEAR(it.model[0], 0.05f, 1e-6f);           // the x scale
  EXPECT_FLOAT_EQ(it.color[0], 0.5f);
  EXPECT_EQ(list.groups[kBody].size() + list.groups[kBodyLo].size(), 1u);
  EXPECT_EQ(list.groups[kArm].size(), 4u);

  // A mesh that is not there: one line at its link.
  urdf.replace(urdf.find("hull.obj"), 8, "gone.obj");
  EXPECT_NE(error_of(dir.write("gone.urdf", urdf)).find(":4:3: links.base_link.visual: mesh 'gone.obj' not found"), std::string::npos)
      << error_of(dir.str() + "/gone.urdf");
}
