// The simulated world: a Bullet dynamics world with a ground plane, wind and several
// quadrotors, each with its own controller. One call to step() is one physics tick:
//   1. scripted events due at this tick fire (pushes start, targets change);
//   2. each drone whose controller is due reads its true state and gets a wrench, which the
//      mixer turns into rotor commands (saturation is reported back to the controller);
//   3. motors follow their commands (first-order lag), rotor forces, drag and pushes are put on
//      the body once;
//   4. Bullet advances exactly one fixed step (it clears the forces afterwards);
//   5. crashes (hard ground impact) and drone-drone contacts are recorded. A non-finite or
//      runaway state is caught at the start of the next step, before any controller reads it.
//      A crashed drone's motors stop; a diverged one leaves the Bullet world. The rest fly on.
// Steps 2-3 touch only each drone's own data, so from 512 drones they are split over two threads
// (at most the cores allotted; DRONESIM_THREADS=N sets N, 1 for serial); results are
// bit-identical either way (tested).
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <btBulletDynamicsCommon.h>

#include "controllers/controller.hpp"
#include "drones/quadrotor.hpp"
#include "engine/downwash.hpp"
#include "engine/dryden.hpp"
#include "engine/flight_world.hpp"
#include "engine/obstacles.hpp"
#include "engine/parallel.hpp"
#include "engine/random.hpp"
#include "engine/ray_cast.hpp"
#include "engine/scene.hpp"

namespace dronesim {

/// Live state of one drone in the world (what changes every step).
struct DroneRuntime {
  const DroneDesc* desc = nullptr;  ///< scene entry
  std::unique_ptr<Quadrotor> quad;  ///< body, rotors, mixer
  std::unique_ptr<ctrl::Controller> controller;
  ctrl::ExternalController* external = nullptr;          ///< the controller, when it takes commands from outside
  ctrl::Setpoint setpoint;                               ///< current reference
  ctrl::Wrench last_wrench;                              ///< last controller output
  bool last_saturated = false;                           ///< mixer clipped the last command
  long control_every = 1;                                ///< physics ticks per controller step
  long control_phase = 0;                                ///< the controller runs when tick % control_every == this
  Eigen::Vector3d push_force = Eigen::Vector3d::Zero();  ///< active scripted push, N
  long push_until_tick = -1;                             ///< push ends before this tick
  bool crashed = false;
  bool in_world = true;  ///< false once removed for diverging
  std::string crash_reason;
  double crash_time = -1.0;                                      ///< s
  int collisions = 0;                                            ///< bumps with other drones (contact after >= 0.2 s apart)
  std::deque<Eigen::Vector3d> waypoints;                         ///< flown in order after the current target, m
  double target_changed_at = 0.0;                                ///< time of the last setpoint change, s
  Eigen::Vector3d position_at_change = Eigen::Vector3d::Zero();  ///< position then, m
  std::optional<TrajectoryDesc> trajectory;                      ///< when set, the setpoint follows it every tick
  Eigen::Vector3d air_W = Eigen::Vector3d::Zero();               ///< the air's velocity at the drone (wind and gusts), m/s
  DrydenGust dryden;                                             ///< its own turbulence (Dryden: per drone, by its height and airspeed)
  SplitMix64 wind_rng;                                           ///< drives its Dryden gusts (its own stream: threads do not matter)
  int obstacle_collisions = 0;                                   ///< bumps into obstacles (contact after >= 0.2 s apart)
  std::string first_obstacle;                                    ///< the first obstacle it hit ("" none)
  double first_obstacle_time = -1.0;                             ///< s
};

class World {
 public:
  /// Builds the world from a scene; `seed` drives the turbulence.
  World(const Scene& scene, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void step();
  unsigned threads() const { return pool_ ? pool_->threads() : 1; }

  double time() const { return static_cast<double>(tick_) * dt_; }
  long tick() const { return tick_; }
  double dt() const { return dt_; }
  const Scene& scene() const { return *scene_; }
  const Eigen::Vector3d& wind() const { return wind_; }

  std::size_t size() const { return drones_.size(); }
  const DroneRuntime& drone(std::size_t i) const { return drones_[i]; }
  /// How many of the scene's scripted events (scene().events, in order) have fired so far.
  std::size_t events_fired() const { return next_event_; }
  btDiscreteDynamicsWorld& bullet() { return *dynamics_; }
  /// The nearest thing (the ground, an obstacle, a drone other than `ignore_drone`) on the segment
  /// from `from` to `to`, world frame; nothing: nullopt (engine/ray_cast.hpp).
  std::optional<RayHit> ray_cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int ignore_drone = -1) const;
  /// Drone i's linear and angular acceleration over the last tick (world frame): its velocity
  /// change divided by dt. Bullet's semi-implicit Euler step adds dt (F + contact forces) / m +
  /// dt g to the velocity, so this holds every force exactly (what an accelerometer feels).
  Eigen::Vector3d acceleration(std::size_t i) const;
  Eigen::Vector3d angular_acceleration(std::size_t i) const;
  /// A full-circle lidar scan from `origin` (engine/ray_cast.hpp's cast_scan), skipping `ignore_drone`.
  void scan(const Eigen::Vector3d& origin, const Eigen::Matrix3d& R_WS, const std::vector<Eigen::Vector3d>& dirs, int azimuths,
            double min_range, double max_range, int ignore_drone, std::vector<std::optional<RayHit>>& out) const;
  /// The obstacles now: the scene's, and those added since (in order; removing one shifts the
  /// later ones down). Where obstacle k is now: its centre.
  const std::vector<ObstacleDesc>& obstacles() const { return obstacles_; }
  Eigen::Vector3d obstacle_position(std::size_t k) const;
  /// Between ticks (Python): a new obstacle (its id after the drones' and any before it), one
  /// put somewhere else (its trajectory, if any, dropped), one taken out. A reset restores the
  /// scene's obstacles.
  std::size_t add_obstacle(ObstacleDesc obstacle);
  void move_obstacle(std::size_t k, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WO);
  void remove_obstacle(std::size_t k);

  // Commands. They take effect from the next step(); the Session calls them at tick boundaries.

  /// Sets a drone's position reference now (GUI clicks and target events); clears its waypoints.
  void set_target(std::size_t i, const Eigen::Vector3d& p_W, std::optional<double> yaw = std::nullopt);
  /// Flies `trajectory` from its start (world time) on, replacing the target and waypoints.
  void set_trajectory(std::size_t drone, const TrajectoryDesc& trajectory);
  /// Appends a waypoint: flown once the drone is within kWaypointRadius of the current target.
  void append_waypoint(std::size_t i, const Eigen::Vector3d& p_W);
  /// Replaces a drone's controller configuration. Validates it (finite, in range, rates that
  /// divide the physics rate, an LQR design that stabilises) and recomputes the schedule. Same
  /// type and rate: the running controller takes the new gains (its integrators carry over).
  /// Otherwise a new controller is built. On failure the old one stays; returns the reason.
  std::string set_controller(std::size_t i, const ctrl::ControllerConfig& config);
  /// The next command of an external controller (rotors, wrench or CTBR, as configured);
  /// "" or why not (the drone's controller is not external, a value is not finite).
  std::string set_external_command(std::size_t i, const Eigen::Vector4d& u);
  /// A world-frame force on a drone's centre of mass for `duration` seconds from the next tick.
  void push(std::size_t i, const Eigen::Vector3d& force_W, double duration);
  /// New steady wind and turbulence (the gust state carries over).
  void set_wind(const WindDesc& wind);
  const WindDesc& wind_desc() const { return wind_desc_; }
  /// Back to the scene's initial state and seed, keeping each drone's current controller
  /// configuration (tuned gains survive a reset, as in a person's tuning session).
  void reset();
  /// Back to tick 0 in place, for learning environments (no rebuild, no allocation): drone i
  /// starts at starts[i] with its scene target, controller state reset (configuration kept),
  /// motors as starts[i].rotor_speed says, crash and contact records cleared, wind back to the
  /// scene's, and `seed` driving the turbulence from now on. Obstacles stay as they are (a
  /// caller that moved them places them again); Bullet's cached contacts are dropped, so the
  /// episode that follows does not depend on the one before.
  void restart(const std::vector<InitialState>& starts, std::uint64_t seed);
  /// Drone i's whole reference (position, velocity, acceleration, yaw) from the next tick, its
  /// waypoints and trajectory dropped.
  void set_setpoint(std::size_t i, const ctrl::Setpoint& setpoint);
  /// The parameters drone i's body flies with (Quadrotor::set_plant); `plant` must outlive
  /// the world or the next call. Its controller keeps the scene's model.
  void set_plant(std::size_t i, const QuadrotorModel& plant) { drones_[i].quad->set_plant(plant); }

  static constexpr double kWaypointRadius = 0.1;  ///< m

 private:
  void build();
  /// Tick 0: the scene's wind, the seed's stream, no contacts or velocities remembered.
  void start_clock();
  void tear_down();
  void retarget(DroneRuntime& d, const Eigen::Vector3d& p_W, std::optional<double> yaw);
  /// The setpoint from the trajectory at this tick (position; velocity, acceleration, jerk
  /// when fed forward).
  void follow_trajectory(DroneRuntime& d) const;
  void fire_events();
  void advance_waypoints();
  void update_wind();
  void check_contacts();
  void apply_downwash();
  void move_obstacles();
  void start_dryden(DroneRuntime& d, std::size_t i);
  void add_obstacle_body(std::size_t k);
  const btCollisionObject* body_or_null(int drone) const;
  void obstacle_contact(DroneRuntime& d, std::size_t drone, std::size_t obstacle, const btPersistentManifold& m);
  void mark_crashed(DroneRuntime& d, const std::string& why);
  /// Steps 2-3 for one drone; returns false when its state diverged (to be removed).
  bool advance(std::size_t i);
  /// Ticks between the attitude's sign references at most (a half turn in 8 ms is 390 rad/s at 1 kHz).
  static constexpr long kSettleEvery = 8;
  static constexpr std::size_t kPrefetchAhead = 4;  ///< drones ahead whose state advance() asks the caches for
  /// From this many drones (3 kB each: fewer fit a core's 1 MiB L2 with Bullet's bodies).
  static constexpr std::size_t kPrefetchFrom = 256;
  /// Where drone i's state lies, read ahead of its turn without touching the drone's own memory
  /// (each address there would be a cache miss of its own before the prefetch could be asked).
  /// Only hints: an entry out of date costs speed, never correctness (a prefetch never faults).
  struct PrefetchEntry {
    const DroneRuntime* runtime;
    const Quadrotor* quad;
    const btRigidBody* body;
    const ctrl::Controller* controller;
    std::size_t controller_bytes;
    long control_every, control_phase;
  };
  /// Drone i's entry in addresses_ (sized to the swarm by build()), after it or its controller changed.
  void note_addresses(std::size_t i);
  void prefetch(const PrefetchEntry& e) const;

  const Scene* scene_;
  std::uint64_t seed_;
  double dt_;
  long tick_ = 0;
  std::size_t next_event_ = 0;
  WindDesc wind_desc_;    ///< current steady wind and turbulence
  Eigen::Vector3d wind_;  ///< steady + gust, m/s
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  // A gust front (scene wind event with `front`): ahead of it the old steady wind.
  Eigen::Vector3d front_dir_ = Eigen::Vector3d::Zero();  ///< unit; zero: no front
  Eigen::Vector3d ahead_wind_ = Eigen::Vector3d::Zero();
  double front_speed_ = 0.0, front_from_ = 0.0, front_t0_ = 0.0;
  std::mt19937_64 rng_;

  // Bullet, in construction order (destroyed in reverse).
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btSequentialImpulseConstraintSolver> solver_;
  std::unique_ptr<btDiscreteDynamicsWorld> dynamics_;
  std::unique_ptr<btCollisionShape> ground_shape_;
  std::unique_ptr<btRigidBody> ground_;
  std::vector<std::unique_ptr<Airframe>> airframes_;              ///< one shape and mixer per model
  std::map<const QuadrotorModel*, const Airframe*> airframe_of_;  ///< model -> its airframe

  std::vector<DroneRuntime> drones_;
  std::vector<PrefetchEntry> addresses_;  ///< per drone, for prefetch()
  std::map<std::pair<int, int>, long> last_touch_;           ///< drone pair -> last tick they were in contact
  std::map<std::pair<int, int>, long> last_obstacle_touch_;  ///< (drone, obstacle) -> last tick in contact
  std::vector<ObstacleDesc> obstacles_;                      ///< the scene's, then those added (World::add_obstacle)
  int next_obstacle_id_ = 0;
  std::size_t kinematic_obstacles_ = 0;  ///< obstacles on a trajectory (moved every tick)
  std::vector<ObstacleShape> obstacle_shapes_;
  std::vector<std::unique_ptr<btDefaultMotionState>> obstacle_motion_;  ///< kinematic ones only (else null)
  std::vector<std::unique_ptr<btRigidBody>> obstacle_bodies_;
  std::vector<Eigen::Vector3d> w_before_;  ///< angular velocities before the step, for the IMU
  std::vector<Eigen::Vector3d> v_before_;  ///< velocities before the step, for impact speeds
  std::vector<char> diverged_;             ///< per drone, set by advance()
  bool waypoints_queued_ = false;          ///< some drone may have waypoints queued (advance_waypoints() looks)
  std::unique_ptr<ParallelFor> pool_;      ///< worker threads, for large swarms only
  std::unique_ptr<Downwash> downwash_;     ///< wakes between drones (world option)
  std::vector<WakeSource> wakes_;          ///< per drone, rebuilt each step
  std::vector<Eigen::Vector3d> downwash_forces_;
};

}  // namespace dronesim
