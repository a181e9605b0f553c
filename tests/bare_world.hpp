// A bare Bullet world with one quadrotor and no controller: rotor speeds are set by the test.
#pragma once

#include <cmath>

#include <btBulletDynamicsCommon.h>

#include "drones/quadrotor.hpp"

namespace dronesim::test {

struct BareWorld {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  Airframe frame;
  Quadrotor quad;
  double dt;
  BareWorld(const QuadrotorModel& m, const InitialState& init, double g, double dt_) : frame(m), quad(m, frame, init, dt_), dt(dt_) {
    world.setGravity(btVector3(0, 0, -g));
    world.addRigidBody(&quad.body());
  }
  ~BareWorld() { world.removeRigidBody(&quad.body()); }
  /// One physics tick, as the World does it (no wind, no push).
  void step() {
    quad.update_motors();
    quad.apply_forces(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    world.stepSimulation(dt, 0);
    quad.settle_attitude_sign();
  }
  void run(double seconds) {
    for (long k = std::lround(seconds / dt); k > 0; --k) step();
  }
};

}  // namespace dronesim::test
