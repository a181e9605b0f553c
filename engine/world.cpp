#include "engine/world.hpp"

#include "engine/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace dronesim {
namespace {

/// Checks the body's own numbers (no conversion to a State: this runs every step for every drone).
bool finite_body(const btRigidBody& b) {
  const btTransform& T = b.getWorldTransform();
  double sum = 0.0;
  for (int r = 0; r < 3; ++r) sum += T.getBasis()[r].x() + T.getBasis()[r].y() + T.getBasis()[r].z();
  const btVector3 v = T.getOrigin() + b.getLinearVelocity() + b.getAngularVelocity();
  return std::isfinite(sum + v.x() + v.y() + v.z());
}

constexpr double kRunawayDistance = 1e5;    // m
constexpr double kRunawaySpeed = 1e3;       // m/s
constexpr std::size_t kParallelFrom = 512;  // drones
constexpr unsigned kMaxThreads = 64;        // DRONESIM_THREADS is capped here
constexpr unsigned kDefaultThreads = 2;     // without DRONESIM_THREADS (at most the cores allotted)
constexpr double kCollisionGap = 0.2;       // s apart before a new contact counts again
const ctrl::State kUnreadState{};           // handed to a controller that reads no state

}  // namespace

World::World(const Scene& scene, std::uint64_t seed) : scene_(&scene), seed_(seed), dt_(1.0 / scene.world.physics_hz) {
  build();
  // The per-drone pass (step 2-3) on two threads by default, for 512 drones or more: with the
  // solver left to the bodies in contact (engine/flight_world.hpp) it is about half of a step,
  // and on the 2-core host measured (README, Performance) the second thread takes full / raw
  // from 1.19-1.22 to 1.03-1.04 at 1000 drones. Two, not every core: more were not measured,
  // and the rest of the step is single-threaded. DRONESIM_THREADS=N sets it (1: serial); never
  // more than the cores this process may use unless asked.
  unsigned threads = std::min(kDefaultThreads, available_cores());
  const char* env = std::getenv("DRONESIM_THREADS");
  if (env) {
    // Capped: more workers than this only queue for the same cores.
    threads = static_cast<unsigned>(std::clamp(std::atoi(env), 1, static_cast<int>(kMaxThreads)));
  }
  if (threads > 1 && drones_.size() >= kParallelFrom) {
    try {
      pool_ = std::make_unique<ParallelFor>(threads);
    } catch (const std::runtime_error&) {
      if (env) throw;  // asked for: say so; by default the pass runs serially (the same results)
    }
  }
  if (scene.world.downwash.enabled) downwash_ = std::make_unique<Downwash>(scene.world.downwash);
}

World::~World() { tear_down(); }

void World::tear_down() {
  // The Bullet world goes first, with every body still in it: its destructor releases each
  // body's broadphase proxy in one pass. Removing the bodies one by one costs a linear search
  // of Bullet's object array each, quadratic in all: 460 s for 1e5 drones.
  dynamics_.reset();
  obstacle_bodies_.clear();
  obstacle_motion_.clear();
  obstacle_shapes_.clear();
  drones_.clear();
  addresses_.clear();
  ground_.reset();
  ground_shape_.reset();
  solver_.reset();
  broadphase_.reset();
  dispatcher_.reset();
  collision_config_.reset();
}

void World::start_clock() {
  tick_ = 0;
  next_event_ = 0;
  wind_desc_ = scene_->world.wind;
  wind_ = wind_desc_.velocity;
  gust_.setZero();
  front_dir_.setZero();
  rng_.seed(seed_);
  last_touch_.clear();
  last_obstacle_touch_.clear();
  v_before_.clear();  // a new run: no tick taken yet (acceleration() reads zero)
  w_before_.clear();
}

void World::build() {
  const Scene& scene = *scene_;
  start_clock();

  // Bullet's default pools hold 4096 manifolds and 4096 collision algorithms (7 MB a world,
  // zeroed at construction); a world needs a few per body, and past the pool Bullet allocates
  // from the heap. Sized to the world, a learning environment's 256 worlds of one drone take
  // 20 MB instead of 1.8 GB.
  btDefaultCollisionConstructionInfo pools;
  const int bodies = static_cast<int>(std::min<std::size_t>(scene.drones.size() + scene.obstacles.size(), 1u << 20));
  pools.m_defaultMaxPersistentManifoldPoolSize = std::clamp(4 * bodies, 32, 4096);
  pools.m_defaultMaxCollisionAlgorithmPoolSize = std::clamp(4 * bodies, 32, 4096);
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  dynamics_ = std::make_unique<FlightDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(), collision_config_.get());
  dynamics_->setGravity(btVector3(0, 0, -scene.world.gravity));

  if (scene.world.ground) {
    // A 4 km slab whose top face is z = 0 rather than a btStaticPlaneShape: the plane's infinite
    // bounding box overlaps every drone in the broadphase, so each airborne drone would cost a
    // narrow-phase test per step; the slab's box only meets drones near the ground.
    ground_shape_ = std::make_unique<btBoxShape>(btVector3(2000.0, 2000.0, 1.0));
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, ground_shape_.get());
    info.m_startWorldTransform.setOrigin(btVector3(0.0, 0.0, -1.0));
    info.m_friction = 0.8;
    ground_ = std::make_unique<btRigidBody>(info);
    ground_->setUserIndex(-1);
    dynamics_->addRigidBody(ground_.get());
  }

  obstacles_ = scene.obstacles;
  next_obstacle_id_ = 2 + static_cast<int>(scene.obstacles.size() + scene.drones.size());
  for (std::size_t k = 0; k < obstacles_.size(); ++k) add_obstacle_body(k);

  // The bodies first, one after the other (with their broadphase entries), and the controllers
  // after: Bullet's passes over the bodies then stride through memory as they do over bodies
  // made alone, instead of over every drone's controller as well.
  std::vector<std::unique_ptr<Quadrotor>> quads(scene.drones.size());
  for (std::size_t i = 0; i < scene.drones.size(); ++i) {
    const DroneDesc& d = scene.drones[i];
    const Airframe*& frame = airframe_of_[d.model.get()];
    if (!frame) {
      airframes_.push_back(std::make_unique<Airframe>(*d.model));
      frame = airframes_.back().get();
    }
    InitialState init = d.init;
    if (init.rotor_speed < 0.0) init.rotor_speed = d.model->hover_speed(scene.world.gravity);
    quads[i] = std::make_unique<Quadrotor>(*d.model, *frame, init, dt_);
    quads[i]->body().setUserIndex(static_cast<int>(i));
    quads[i]->set_ground_effect(scene.world.ground && d.ground_effect);
    dynamics_->addRigidBody(&quads[i]->body());
  }
  drones_.reserve(scene.drones.size());
  for (std::size_t i = 0; i < scene.drones.size(); ++i) {
    const DroneDesc& d = scene.drones[i];
    DroneRuntime r;
    r.desc = &d;
    r.quad = std::move(quads[i]);
    r.controller = ctrl::make_controller(d.controller, d.model->vehicle(scene.world.gravity), d.lqr_design);
    r.external = dynamic_cast<ctrl::ExternalController*>(r.controller.get());
    r.control_every = std::lround(scene.world.physics_hz / d.controller.rate_hz);
    r.setpoint.p_W = d.target;
    r.setpoint.yaw = d.yaw;
    r.trajectory = d.trajectory;
    if (r.trajectory && r.trajectory->yaw) r.setpoint.yaw = *r.trajectory->yaw;
    r.position_at_change = d.init.p_W;
    r.air_W = wind_;
    if (wind_desc_.dryden.enabled) start_dryden(r, i);
    drones_.push_back(std::move(r));
  }
  addresses_.resize(drones_.size());
  for (std::size_t i = 0; i < drones_.size(); ++i) note_addresses(i);
}

void World::start_dryden(DroneRuntime& d, std::size_t i) {
  // Each drone its own stream (stream 0 is the world's), drawn in the stationary state.
  d.wind_rng.seed(stream_seed(seed_, 1 + i));
  Eigen::Matrix<double, 5, 1> n;
  for (int k = 0; k < 5; ++k) n[k] = standard_normal(d.wind_rng);
  d.dryden.start(n);
}

void World::add_obstacle_body(std::size_t k) {
  const ObstacleDesc& o = obstacles_[k];
  obstacle_shapes_.push_back(make_obstacle_shape(o));
  const btTransform start(to_bt(o.q_WO), to_bt(dronesim::obstacle_position(o, time())));
  // A moving obstacle is kinematic: Bullet reads its pose from the motion state each step and
  // gives it the velocity that took it there, so contacts with it push drones along.
  std::unique_ptr<btDefaultMotionState> motion;
  if (o.trajectory) motion = std::make_unique<btDefaultMotionState>(start);
  btRigidBody::btRigidBodyConstructionInfo info(0.0, motion.get(), obstacle_shapes_.back().shape.get());
  info.m_startWorldTransform = start;
  info.m_friction = 0.5;
  auto body = std::make_unique<btRigidBody>(info);
  body->setUserIndex(obstacle_user_index(k));
  if (o.trajectory) {
    ++kinematic_obstacles_;
    body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
    body->setActivationState(DISABLE_DEACTIVATION);
  }
  dynamics_->addRigidBody(body.get());
  obstacle_motion_.push_back(std::move(motion));
  obstacle_bodies_.push_back(std::move(body));
}

std::size_t World::add_obstacle(ObstacleDesc obstacle) {
  obstacle.id = next_obstacle_id_++;
  obstacles_.push_back(std::move(obstacle));
  add_obstacle_body(obstacles_.size() - 1);
  return obstacles_.size() - 1;
}

void World::move_obstacle(std::size_t k, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& q_WO) {
  ObstacleDesc& o = obstacles_[k];
  o.position = p_W;
  o.q_WO = q_WO.normalized();
  if (o.trajectory) {
    // Held where it is put from now on: a static body again.
    o.trajectory.reset();
    --kinematic_obstacles_;
    btRigidBody& b = *obstacle_bodies_[k];
    b.setCollisionFlags(b.getCollisionFlags() & ~btCollisionObject::CF_KINEMATIC_OBJECT);
    b.setMotionState(nullptr);
    obstacle_motion_[k].reset();
    b.setLinearVelocity(btVector3(0, 0, 0));
  }
  obstacle_bodies_[k]->setWorldTransform(btTransform(to_bt(o.q_WO), to_bt(o.position)));
  dynamics_->updateSingleAabb(obstacle_bodies_[k].get());
}

void World::remove_obstacle(std::size_t k) {
  if (obstacles_[k].trajectory) --kinematic_obstacles_;
  dynamics_->removeRigidBody(obstacle_bodies_[k].get());
  obstacle_bodies_.erase(obstacle_bodies_.begin() + static_cast<std::ptrdiff_t>(k));
  obstacle_motion_.erase(obstacle_motion_.begin() + static_cast<std::ptrdiff_t>(k));
  obstacle_shapes_.erase(obstacle_shapes_.begin() + static_cast<std::ptrdiff_t>(k));
  obstacles_.erase(obstacles_.begin() + static_cast<std::ptrdiff_t>(k));
  for (std::size_t j = k; j < obstacle_bodies_.size(); ++j) obstacle_bodies_[j]->setUserIndex(obstacle_user_index(j));
  // Contacts remembered with the later obstacles move down with them.
  std::map<std::pair<int, int>, long> touches;
  for (const auto& [key, tick] : last_obstacle_touch_) {
    if (key.second == static_cast<int>(k)) continue;
    touches[{key.first, key.second > static_cast<int>(k) ? key.second - 1 : key.second}] = tick;
  }
  last_obstacle_touch_ = std::move(touches);
}

void World::reset() {
  std::vector<ctrl::ControllerConfig> configs;
  for (const auto& d : drones_) configs.push_back(d.controller->config());
  tear_down();
  build();
  // The configurations were valid when they were set, so these cannot fail.
  for (std::size_t i = 0; i < drones_.size(); ++i) set_controller(i, configs[i]);
}

void World::restart(const std::vector<InitialState>& starts, std::uint64_t seed) {
  const Scene& scene = *scene_;
  seed_ = seed;
  start_clock();
  btOverlappingPairCache* pairs = dynamics_->getBroadphase()->getOverlappingPairCache();
  for (std::size_t i = 0; i < drones_.size(); ++i) {
    DroneRuntime& r = drones_[i];
    const DroneDesc& d = *r.desc;
    btRigidBody& body = r.quad->body();
    if (r.in_world) {
      // The pairs (and their contact manifolds, warm-start impulses) of the last episode go.
      pairs->cleanProxyFromPairs(body.getBroadphaseHandle(), dispatcher_.get());
    }
    InitialState init = starts[i];
    if (init.rotor_speed < 0.0) init.rotor_speed = r.quad->model().hover_speed(scene.world.gravity);
    r.quad->reset(init);
    if (!r.in_world) {
      dynamics_->addRigidBody(&body);
      r.in_world = true;
    } else {
      dynamics_->updateSingleAabb(&body);
    }
    r.controller->reset();
    r.setpoint = ctrl::Setpoint{};
    r.setpoint.p_W = d.target;
    r.setpoint.yaw = d.yaw;
    r.trajectory = d.trajectory;
    if (r.trajectory && r.trajectory->yaw) r.setpoint.yaw = *r.trajectory->yaw;
    r.last_wrench = ctrl::Wrench{};
    r.last_saturated = false;
    r.push_force.setZero();
    r.push_until_tick = -1;
    r.crashed = false;
    r.crash_reason.clear();
    r.crash_time = -1.0;
    r.collisions = 0;
    r.waypoints.clear();
    r.target_changed_at = 0.0;
    r.position_at_change = init.p_W;
    r.air_W = wind_;
    r.obstacle_collisions = 0;
    r.first_obstacle.clear();
    r.first_obstacle_time = -1.0;
    if (wind_desc_.dryden.enabled) start_dryden(r, i);
  }
}

void World::set_setpoint(std::size_t i, const ctrl::Setpoint& setpoint) {
  DroneRuntime& d = drones_[i];
  d.waypoints.clear();
  d.trajectory.reset();
  const bool moved = setpoint.p_W != d.setpoint.p_W;
  d.setpoint = setpoint;
  if (moved) {
    d.target_changed_at = time();
    d.position_at_change = d.quad->position();
  }
}

void World::set_trajectory(std::size_t i, const TrajectoryDesc& trajectory) {
  DroneRuntime& d = drones_[i];
  d.waypoints.clear();
  d.trajectory = trajectory;
  if (trajectory.yaw) d.setpoint.yaw = *trajectory.yaw;
  d.target_changed_at = time();
  d.position_at_change = d.quad->position();
}

void World::follow_trajectory(DroneRuntime& d) const {
  const TrajectoryDesc& tr = *d.trajectory;
  const ctrl::TrajectoryPoint q = ctrl::TimedTrajectory::at(*tr.shape, tr.start, tr.loop, tr.ramp, time());
  d.setpoint.p_W = q.p;
  if (tr.feedforward) {
    d.setpoint.v_W = q.v;
    d.setpoint.a_W = q.a;
    d.setpoint.j_W = q.j;
  }
}

void World::set_target(std::size_t i, const Eigen::Vector3d& p_W, std::optional<double> yaw) {
  drones_[i].waypoints.clear();
  if (drones_[i].trajectory) {
    // Off the trajectory: hold the new target, with nothing left to feed forward.
    drones_[i].trajectory.reset();
    drones_[i].setpoint.v_W = drones_[i].setpoint.a_W = drones_[i].setpoint.j_W = Eigen::Vector3d::Zero();
  }
  retarget(drones_[i], p_W, yaw);
}

void World::retarget(DroneRuntime& d, const Eigen::Vector3d& p_W, std::optional<double> yaw) {
  d.setpoint.p_W = p_W;
  if (yaw) d.setpoint.yaw = *yaw;
  d.target_changed_at = time();
  d.position_at_change = d.quad->position();
}

void World::append_waypoint(std::size_t i, const Eigen::Vector3d& p_W) {
  drones_[i].waypoints.push_back(p_W);
  waypoints_queued_ = true;
}

void World::advance_waypoints() {
  if (!waypoints_queued_) return;  // no pass over every drone (a cache miss each in a large swarm)
  bool queued = false;
  for (DroneRuntime& d : drones_) {
    if (d.waypoints.empty()) continue;
    queued = true;
    if (d.crashed || (d.quad->position() - d.setpoint.p_W).norm() > kWaypointRadius) continue;
    const Eigen::Vector3d next = d.waypoints.front();
    d.waypoints.pop_front();
    retarget(d, next, std::nullopt);
  }
  waypoints_queued_ = queued;
}

std::string World::set_controller(std::size_t i, const ctrl::ControllerConfig& config) {
  const double physics_hz = scene_->world.physics_hz;
  if (const std::string why = ctrl::validate(config, physics_hz); !why.empty()) return why;
  DroneRuntime& d = drones_[i];
  const ctrl::ControllerConfig& old = d.controller->config();
  if (config.type == old.type && config.rate_hz == old.rate_hz && config.position_rate_hz == old.position_rate_hz &&
      config.type != ctrl::ControllerType::lqr) {
    d.controller->set_config(config);
  } else {
    try {
      d.controller = ctrl::make_controller(config, d.desc->model->vehicle(scene_->world.gravity));
      d.external = dynamic_cast<ctrl::ExternalController*>(d.controller.get());
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
  }
  const long every = std::lround(physics_hz / config.rate_hz);
  if (every != d.control_every) {
    // A new rate: the schedule restarts now, so the next tick is a control tick.
    d.control_every = every;
    d.control_phase = tick_ % every;
  }
  note_addresses(i);
  return {};
}

std::string World::set_external_command(std::size_t i, const Eigen::Vector4d& u) {
  DroneRuntime& d = drones_[i];
  if (!d.external) return "drone '" + d.desc->name + "' does not take commands (its controller is not external)";
  if (!u.allFinite()) return "commands must be finite";
  d.external->set_command(u);
  return {};
}

void World::push(std::size_t i, const Eigen::Vector3d& force_W, double duration) {
  DroneRuntime& d = drones_[i];
  d.push_force = force_W;
  d.push_until_tick = tick_ + std::max(1L, std::lround(duration / dt_));
}

void World::set_wind(const WindDesc& wind) {
  const bool was_dryden = wind_desc_.dryden.enabled;
  wind_desc_ = wind;
  if (wind_desc_.dryden.enabled && !was_dryden) {
    for (std::size_t i = 0; i < drones_.size(); ++i) start_dryden(drones_[i], i);
  }
  front_dir_.setZero();  // a wind set by hand is everywhere at once
  if (wind_desc_.turbulence <= 0.0) gust_.setZero();
  wind_ = wind_desc_.velocity + gust_;
}

void World::fire_events() {
  const auto& events = scene_->events;
  while (next_event_ < events.size() && events[next_event_].tick <= tick_) {
    const EventDesc& e = events[next_event_++];
    if (e.kind == EventDesc::Kind::push) {
      push(e.drone, e.force, e.duration);
    } else if (e.kind == EventDesc::Kind::fault) {
      drones_[static_cast<std::size_t>(e.drone)].quad->set_rotor_fault(e.rotor, e.thrust_factor, e.stuck_speed);
    } else if (e.kind == EventDesc::Kind::wind) {
      ahead_wind_ = wind_desc_.velocity;
      set_wind(e.wind);
      front_dir_ = e.front_direction;
      front_speed_ = e.front_speed;
      front_from_ = e.front_from;
      front_t0_ = time();
    } else if (e.kind == EventDesc::Kind::trajectory) {
      set_trajectory(e.drone, *e.trajectory);
    } else {
      set_target(e.drone, e.target, e.yaw);
    }
  }
}

void World::update_wind() {
  const WindDesc& w = wind_desc_;
  if (w.turbulence <= 0.0) return;
  // Ornstein-Uhlenbeck gusts: stationary std. dev. `turbulence`, correlation time tau.
  const double a = std::exp(-dt_ / w.turbulence_tau);
  const double b = w.turbulence * std::sqrt(1.0 - a * a);
  for (int k = 0; k < 3; ++k) gust_[k] = a * gust_[k] + b * standard_normal(rng_);
  wind_ = w.velocity + gust_;
}

void World::mark_crashed(DroneRuntime& d, const std::string& why) {
  if (d.crashed) return;
  d.crashed = true;
  d.crash_reason = why;
  d.crash_time = time();
  d.quad->set_rotor_commands(Eigen::Vector4d::Zero());
}

void World::note_addresses(std::size_t i) {
  const DroneRuntime& d = drones_[i];
  addresses_[i] = {&d, d.quad.get(), &d.quad->body(), d.controller.get(), d.controller->object_bytes(), d.control_every, d.control_phase};
}

void World::prefetch(const PrefetchEntry& e) const {
  // A drone's state lies in four heap objects (its runtime, its Quadrotor, the rigid body, the
  // controller), about 3 kB; beyond the caches (thousands of drones) the pass waits on each in
  // turn unless they are asked for a few drones ahead. The controller only on its ticks.
  const auto lines = [](const void* p, std::size_t from, std::size_t to) {
    for (std::size_t off = from; off < to; off += 64) __builtin_prefetch(static_cast<const char*>(p) + off);
  };
  lines(e.runtime, 0, 256);
  lines(e.runtime, 384, 512);
  lines(e.quad, 0, sizeof(Quadrotor));
  const btRigidBody* b = e.body;
  lines(b, 0, 192);
  lines(&b->getInvInertiaTensorWorld(), 0, 64);
  lines(&b->getLinearVelocity(), 0, 64);
  lines(&b->getTotalForce(), 0, 64);
  if (tick_ % e.control_every == e.control_phase) lines(e.controller, 0, e.controller_bytes);
}

bool World::advance(std::size_t i) {
  DroneRuntime& d = drones_[i];
  Quadrotor& q = *d.quad;
  const btRigidBody& b = q.body();
  const bool finite = finite_body(b);
  if (!finite || b.getWorldTransform().getOrigin().length2() > kRunawayDistance * kRunawayDistance ||
      b.getLinearVelocity().length2() > kRunawaySpeed * kRunawaySpeed) {
    mark_crashed(d, finite ? "diverged (runaway state)" : "diverged (non-finite state)");
    return false;
  }
  // The attitude Bullet reached last step becomes the sign reference, in this per-drone pass
  // rather than one of its own: on the ticks the controller reads it, every tick for a crashed
  // drone (it may tumble), and at least every kSettleEvery ticks otherwise. Any reference less
  // than a half turn from the body picks the same sign, so state() and the telemetry read the
  // same numbers as with a reference settled every tick; the matrix-to-quaternion conversion
  // is spared on the other ticks.
  const bool control_due = !d.crashed && tick_ % d.control_every == d.control_phase;
  if (control_due || d.crashed || tick_ % kSettleEvery == 0) q.settle_attitude_sign();
  if (control_due) {
    if (d.trajectory) follow_trajectory(d);
    const bool rotors_given = d.external && d.external->given() && d.external->config().input == ctrl::ExternalInput::rotors;
    // Rotor speeds from outside: the external controller's (logged) wrench reads no state, so
    // the state's conversion is spared (the learning environments' hot path).
    d.last_wrench = d.controller->update(rotors_given ? kUnreadState : q.settled_state(), d.setpoint);
    if (rotors_given) {
      // Rotor speeds from outside, within the motors' range; the mixer is not involved.
      const QuadrotorModel& m = q.model();
      const Eigen::Vector4d w = d.external->command().cwiseMax(m.w_min).cwiseMin(m.w_max);
      d.last_saturated = w != d.external->command();
      q.set_rotor_commands(w);
    } else {
      const Allocation a = q.mixer().allocate(d.last_wrench.as_vector());
      d.last_saturated = a.saturated || d.controller->diagnostics().thrust_limited;
      d.controller->report_saturation(a.saturated);
      q.set_rotor_commands(a.w_cmd);
    }
  }
  q.update_motors();
  const bool pushing = tick_ < d.push_until_tick;
  // Behind a gust front (or with none) the current wind; ahead of it the old steady one.
  const bool ahead = front_dir_.squaredNorm() > 0.0 &&
                     front_dir_.dot(to_eigen(b.getWorldTransform().getOrigin())) > front_from_ + front_speed_ * (time() - front_t0_);
  d.air_W = ahead ? ahead_wind_ : wind_;
  if (wind_desc_.dryden.enabled) {
    // The drone's own gusts, by its height and its airspeed through the mean wind.
    const Eigen::Vector3d p = to_eigen(b.getWorldTransform().getOrigin());
    const Eigen::Vector3d v = to_eigen(b.getLinearVelocity());
    const DrydenScales scales = dryden_scales(wind_desc_.dryden.w20, p.z());
    const Eigen::Vector3d n(standard_normal(d.wind_rng), standard_normal(d.wind_rng), standard_normal(d.wind_rng));
    d.air_W += gust_frame(d.air_W) * d.dryden.step(scales, (v - d.air_W).norm(), dt_, n);
  }
  q.apply_forces(d.air_W, pushing ? d.push_force : Eigen::Vector3d::Zero());
  v_before_[i] = to_eigen(b.getLinearVelocity());
  w_before_[i] = to_eigen(b.getAngularVelocity());
  return true;
}

void World::step() {
  fire_events();
  update_wind();

  v_before_.resize(drones_.size());
  w_before_.resize(drones_.size());
  diverged_.assign(drones_.size(), 0);
  const bool ask_ahead = drones_.size() >= kPrefetchFrom;
  const auto chunk = [this, ask_ahead](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      // Past the block's end too (only hints: the next block may be another thread's).
      if (ask_ahead && i + kPrefetchAhead < addresses_.size()) prefetch(addresses_[i + kPrefetchAhead]);
      if (drones_[i].in_world) diverged_[i] = advance(i) ? 0 : 1;
    }
  };
  if (pool_) pool_->run(drones_.size(), chunk);
  else chunk(0, drones_.size());
  // Leaving the Bullet world is not thread-safe: done here, in index order.
  for (std::size_t i = 0; i < drones_.size(); ++i) {
    if (!diverged_[i]) continue;
    dynamics_->removeRigidBody(&drones_[i].quad->body());
    drones_[i].in_world = false;
  }

  if (downwash_) apply_downwash();
  if (kinematic_obstacles_ > 0) move_obstacles();

  // maxSubSteps = 0: exactly one step of dt_, no interpolation, forces cleared afterwards.
  dynamics_->stepSimulation(dt_, 0);
  ++tick_;
  check_contacts();
  advance_waypoints();
}

void World::apply_downwash() {
  const double g = scene_->world.gravity;
  wakes_.resize(drones_.size());
  for (std::size_t i = 0; i < drones_.size(); ++i) {
    const DroneRuntime& d = drones_[i];
    const QuadrotorModel& m = d.quad->model();
    WakeSource& w = wakes_[i];
    w.p_W = to_eigen(d.quad->body().getWorldTransform().getOrigin());
    w.prop_radius = m.prop_radius;
    const Eigen::Vector4d& s = d.quad->mean_rotor_speeds();
    w.thrust = m.c_f * s.cwiseAbs2().sum();
    w.hover_thrust = std::max(1e-9, m.mass * g);
    w.active = d.in_world && !d.crashed;
  }
  downwash_->forces(wakes_, downwash_forces_);
  for (std::size_t i = 0; i < drones_.size(); ++i) {
    if (drones_[i].in_world && downwash_forces_[i].z() != 0.0) {
      drones_[i].quad->body().applyCentralForce(to_bt(downwash_forces_[i]));
    }
  }
}

void World::move_obstacles() {
  // Each kinematic obstacle to where its trajectory is at the end of this tick.
  const double t = time() + dt_;
  for (std::size_t k = 0; k < obstacle_motion_.size(); ++k) {
    if (!obstacle_motion_[k]) continue;
    const ObstacleDesc& o = obstacles_[k];
    obstacle_motion_[k]->setWorldTransform(btTransform(to_bt(o.q_WO), to_bt(dronesim::obstacle_position(o, t))));
  }
}

Eigen::Vector3d World::obstacle_position(std::size_t k) const { return to_eigen(obstacle_bodies_[k]->getWorldTransform().getOrigin()); }

const btCollisionObject* World::body_or_null(int drone) const {
  return drone >= 0 ? &drones_[static_cast<std::size_t>(drone)].quad->body() : nullptr;
}

Eigen::Vector3d World::acceleration(std::size_t i) const {
  if (i >= v_before_.size()) return Eigen::Vector3d::Zero();  // before the first tick
  return (to_eigen(drones_[i].quad->body().getLinearVelocity()) - v_before_[i]) / dt_;
}

Eigen::Vector3d World::angular_acceleration(std::size_t i) const {
  if (i >= w_before_.size()) return Eigen::Vector3d::Zero();
  return (to_eigen(drones_[i].quad->body().getAngularVelocity()) - w_before_[i]) / dt_;
}

std::optional<RayHit> World::ray_cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to, int ignore_drone) const {
  return cast_ray(*dynamics_, from, to, body_or_null(ignore_drone));
}

void World::scan(const Eigen::Vector3d& origin, const Eigen::Matrix3d& R_WS, const std::vector<Eigen::Vector3d>& dirs, int azimuths,
                 double min_range, double max_range, int ignore_drone, std::vector<std::optional<RayHit>>& out) const {
  cast_scan(*dynamics_, origin, R_WS, dirs, azimuths, min_range, max_range, body_or_null(ignore_drone), out);
}

void World::obstacle_contact(DroneRuntime& d, std::size_t drone, std::size_t obstacle, const btPersistentManifold& m) {
  const auto key = std::make_pair(static_cast<int>(drone), static_cast<int>(obstacle));
  const auto it = last_obstacle_touch_.find(key);
  const bool new_bump = it == last_obstacle_touch_.end() || static_cast<double>(tick_ - it->second) * dt_ > kCollisionGap;
  last_obstacle_touch_[key] = tick_;
  if (!new_bump) return;
  ++d.obstacle_collisions;
  const std::string& name = obstacles_[obstacle].name;
  if (d.first_obstacle.empty()) {
    d.first_obstacle = name;
    d.first_obstacle_time = time();
  }
  // The impact: the approach speed along the contact normal, relative to the (moving) obstacle.
  const Eigen::Vector3d n = to_eigen(m.getContactPoint(0).m_normalWorldOnB).normalized();
  const Eigen::Vector3d rel = v_before_[drone] - to_eigen(obstacle_bodies_[obstacle]->getLinearVelocity());
  const double impact = std::abs(rel.dot(n));
  if (impact > scene_->world.crash_speed) mark_crashed(d, "hit obstacle '" + name + "' at " + std::to_string(impact) + " m/s");
}

void World::check_contacts() {
  const int n = dispatcher_->getNumManifolds();
  for (int m = 0; m < n; ++m) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(m);
    if (man->getNumContacts() == 0) continue;
    bool really = false;
    for (int c = 0; c < man->getNumContacts(); ++c) really = really || man->getContactPoint(c).getDistance() <= 0.0;
    if (!really) continue;
    const int a = man->getBody0()->getUserIndex();
    const int b = man->getBody1()->getUserIndex();
    if (a >= 0 && b >= 0) {
      // One collision per bump: contacts that break and re-form within kCollisionGap are the same.
      const auto pair = std::make_pair(std::min(a, b), std::max(a, b));
      const auto it = last_touch_.find(pair);
      if (it == last_touch_.end() || static_cast<double>(tick_ - it->second) * dt_ > kCollisionGap) {
        ++drones_[a].collisions;
        ++drones_[b].collisions;
      }
      last_touch_[pair] = tick_;
      continue;
    }
    const int i = std::max(a, b);  // the drone touching the ground or an obstacle
    if (i < 0) continue;
    DroneRuntime& d = drones_[i];
    const int other = std::min(a, b);
    if (is_obstacle_index(other)) {
      obstacle_contact(d, static_cast<std::size_t>(i), obstacle_of_index(other), *man);
      continue;
    }
    const double impact = -v_before_[i].z();
    if (impact > scene_->world.crash_speed) {
      mark_crashed(d, "hit the ground at " + std::to_string(impact) + " m/s");
    }
  }
}

}  // namespace dronesim
