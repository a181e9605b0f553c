// Quadrotor model: the immutable parameters of one airframe, loaded from assets/drones/*.yaml.
// Units: kg, m, s, rad/s, N, N*m. Body frame FLU with its origin at the centre of mass and its
// axes along the principal axes of inertia.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "controllers/controller.hpp"
#include "drones/mixer.hpp"
#include "drones/sensor_desc.hpp"

namespace dronesim {

/// A mesh that draws the airframe in place of dronesim's own (a URDF's <visual> meshes).
struct ModelVisual {
  std::string file;                                        ///< mesh file (read by assimp where the scene loads)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();         ///< per axis, of the mesh's own frame
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< the mesh's frame in the body frame (origin: the COM)
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();        ///< its material's colour...
  bool coloured = false;                                   ///< ...when it has one (else the drone's)
};

struct QuadrotorModel {
  std::string name;                                                                   ///< e.g. "seed_quad"
  std::string file;                                                                   ///< file it was read from
  double mass = 1.0;                                                                  ///< kg
  Eigen::Vector3d inertia = Eigen::Vector3d(0.01, 0.01, 0.018);                       ///< principal moments Ixx, Iyy, Izz, kg*m^2
  Eigen::Matrix<double, 3, 4> rotor_positions = Eigen::Matrix<double, 3, 4>::Zero();  ///< body frame, m
  Eigen::Vector4d spins = Eigen::Vector4d(-1, 1, -1, 1);                              ///< reaction-torque sign s_i per rotor
  double c_f = 1e-5;                                                                  ///< thrust coefficient, N/(rad/s)^2
  double c_d = 1e-6;                                                                  ///< reaction-torque coefficient, N*m/(rad/s)^2
  double motor_tau = 0.02;                                                            ///< first-order motor time constant, s
  double w_min = 0.0;                                                                 ///< rotor speed lower limit, rad/s
  double w_max = 1000.0;                                                              ///< rotor speed upper limit, rad/s
  Eigen::Vector3d drag_linear = Eigen::Vector3d::Zero();                              ///< body-axis drag, N/(m/s)
  Eigen::Vector3d drag_rotor = Eigen::Vector3d::Zero();                      ///< rotor-induced drag, N/((rad/s)*(m/s)), times sum |w_i|
  Eigen::Vector3d collision_half_extents = Eigen::Vector3d(0.3, 0.3, 0.05);  ///< box, m
  double prop_radius = 0.1;                                                  ///< m: rendering, and ground effect
  double rotor_inertia = 0.0;                                                ///< J_r of one rotor + propeller about its axis, kg*m^2
  bool ground_effect = false;         ///< thrust gain near the ground (default: on when the file gives prop_radius)
  ctrl::ControllerConfig controller;  ///< default controller and gains
  std::vector<SensorDesc> sensors;    ///< the airframe's own sensors, taken by a drone that names them
  std::vector<ModelVisual> visuals;   ///< drawn instead of the built-in hub, arms and propellers (none: those)

  double arm_length() const;  ///< mean distance of the rotors from the COM in the xy plane, m
  double max_thrust() const { return 4.0 * c_f * w_max * w_max; }
  double hover_speed(double gravity = ctrl::kDefaultGravity) const;  ///< rotor speed when each rotor carries m g / 4, rad/s
  Mixer mixer() const { return Mixer(rotor_positions, spins, c_f, c_d, w_min, w_max); }
  ctrl::VehicleParams vehicle(double gravity) const;
};

/// Loads a model file (YAML, or URDF by its .urdf ending: drones/urdf.hpp); errors are
/// InputError with file, line, column and field.
QuadrotorModel load_model(const std::string& path);

/// Reports a model's first implausible field (it must not return: it throws).
using ModelFail = std::function<void(std::string_view field, const std::string& what)>;
/// The checks every model passes whatever its file format: mass and inertia within bounds and
/// a rigid body's, rotors that lift it, a well-conditioned mixer, propellers that fit the arms.
void check_model(const QuadrotorModel& model, const ModelFail& fail);

}  // namespace dronesim
