// What a frame shows, copied out of the World: plain data with no Bullet or controller in it,
// so the renderer never reads the live simulation (as MuJoCo's mjvScene). Units SI, world frame.
#pragma once

#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace dronesim {

class World;

struct DroneVisual;  // engine/mesh.hpp

struct DroneSnapshot {
  std::string name;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();                                      ///< m
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();                           ///< attitude
  Eigen::Vector3d color = Eigen::Vector3d::Ones();                                    ///< RGB in [0, 1]
  Eigen::Matrix<double, 3, 4> rotor_positions = Eigen::Matrix<double, 3, 4>::Zero();  ///< body frame, m
  Eigen::Vector4d spins = Eigen::Vector4d::Ones();                                    ///< +1 / -1 per rotor
  Eigen::Vector4d rotor_angles = Eigen::Vector4d::Zero();                             ///< propeller angles, rad
  double arm_length = 0.1;                                                            ///< m (scales the meshes)
  double prop_radius = 0.05;                                                          ///< m
  Eigen::Vector3d target = Eigen::Vector3d::Zero();                                   ///< position setpoint, m
  std::vector<Eigen::Vector3d> waypoints;                                             ///< queued after the target, m
  Eigen::Vector3d push_W = Eigen::Vector3d::Zero();                                   ///< the push acting now (zero: none), N
  double weight = 1.0;                                                                ///< m g, N (the push arrow's scale)
  bool crashed = false;
  bool selected = false;  ///< set by the GUI
  int id = 0;             ///< segmentation id (Scene::drone_id)
  /// The model's own meshes, drawn instead of the built-in airframe (null or empty: none).
  std::shared_ptr<const std::vector<DroneVisual>> visuals;
};

struct TriangleMesh;

/// An obstacle as drawn: a unit shape (or its own mesh) scaled and placed.
struct ObstacleSnapshot {
  enum class Shape { box, cylinder, sphere, mesh };
  Shape shape = Shape::box;
  std::shared_ptr<const TriangleMesh> mesh;       ///< mesh: its triangles (already scaled)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< centre, m
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< of the unit shape (box: its sides; cylinder: r, r, h; sphere: r, r, r)
  Eigen::Vector3d color = Eigen::Vector3d::Ones();
  double bounding_radius = 0.0;  ///< m, about p_W
  int id = 0;                    ///< segmentation id
};

struct Snapshot {
  double time = 0.0;  ///< s
  bool ground = true;
  Eigen::Vector3d wind = Eigen::Vector3d::Zero();  ///< m/s
  std::vector<DroneSnapshot> drones;
  std::vector<ObstacleSnapshot> obstacles;
  std::vector<std::vector<Eigen::Vector3f>> trails;  ///< per drone, oldest first (may be empty)
};

Snapshot take_snapshot(const World& world);

/// Recent positions per drone, sampled once per snapshot time, kept for `seconds`.
class Trails {
 public:
  /// Adds the snapshot's positions (once per distinct time) and copies the trails into it.
  void record(Snapshot& snapshot, double seconds);
  void clear() {
    points_.clear();
    times_.clear();
  }

 private:
  std::vector<std::deque<Eigen::Vector3f>> points_;
  std::vector<std::deque<double>> times_;
  double last_time_ = -1.0;
};

}  // namespace dronesim
