#include "engine/snapshot.hpp"

#include "engine/world.hpp"

namespace dronesim {

Snapshot take_snapshot(const World& world) {
  Snapshot s;
  s.time = world.time();
  s.ground = world.scene().world.ground;
  s.wind = world.wind();
  s.drones.resize(world.size());
  for (std::size_t i = 0; i < world.size(); ++i) {
    const DroneRuntime& d = world.drone(i);
    const QuadrotorModel& m = d.quad->model();
    const ctrl::State x = d.quad->state();
    DroneSnapshot& o = s.drones[i];
    o.p_W = x.p_W;
    o.q_WB = x.q_WB;
    o.color = d.desc->color;
    o.rotor_positions = m.rotor_positions;
    o.spins = m.spins;
    o.rotor_angles = d.quad->rotor_angles();
    o.arm_length = m.arm_length();
    o.prop_radius = m.prop_radius;
    o.target = d.setpoint.p_W;
    o.waypoints.assign(d.waypoints.begin(), d.waypoints.end());
    o.crashed = d.crashed;
    o.name = d.desc->name;
    o.visuals = d.desc->visuals;
    o.id = world.scene().drone_id(i);
    o.weight = m.mass * world.scene().world.gravity;
    if (d.push_until_tick > world.tick()) o.push_W = d.push_force;
  }
  const std::vector<ObstacleDesc>& obstacles = world.obstacles();
  s.obstacles.resize(obstacles.size());
  for (std::size_t k = 0; k < obstacles.size(); ++k) {
    const ObstacleDesc& d = obstacles[k];
    ObstacleSnapshot& o = s.obstacles[k];
    o.shape = static_cast<ObstacleSnapshot::Shape>(d.shape);
    o.mesh = d.mesh;
    o.p_W = world.obstacle_position(k);
    o.q_WO = d.q_WO;
    o.scale = d.shape == ObstacleDesc::Shape::box        ? d.size
              : d.shape == ObstacleDesc::Shape::cylinder ? Eigen::Vector3d(d.radius, d.radius, d.height)
              : d.shape == ObstacleDesc::Shape::sphere   ? Eigen::Vector3d::Constant(d.radius)
                                                         : Eigen::Vector3d::Ones();
    o.color = d.color;
    o.bounding_radius = d.bounding_radius();
    o.id = d.id;
  }
  return s;
}

void Trails::record(Snapshot& snapshot, double seconds) {
  const std::size_t n = snapshot.drones.size();
  if (points_.size() != n || snapshot.time < last_time_) {
    points_.assign(n, {});
    times_.assign(n, {});
  }
  if (snapshot.time != last_time_) {
    last_time_ = snapshot.time;
    for (std::size_t i = 0; i < n; ++i) {
      points_[i].push_back(snapshot.drones[i].p_W.cast<float>());
      times_[i].push_back(snapshot.time);
      while (!times_[i].empty() && times_[i].front() < snapshot.time - seconds) {
        times_[i].pop_front();
        points_[i].pop_front();
      }
    }
  }
  snapshot.trails.resize(n);
  for (std::size_t i = 0; i < n; ++i) snapshot.trails[i].assign(points_[i].begin(), points_[i].end());
}

}  // namespace dronesim
