// Bullet's discrete dynamics world, less two of the three transform integrations it runs per
// body per step that do nothing in a world like ours.
//
// btDiscreteDynamicsWorld integrates every body's transform three times a step
// (btTransformUtil::integrateTransform: a quaternion exponential, a matrix-to-quaternion and a
// quaternion-to-matrix, one sin and one cos each):
//   1. predictUnconstraintMotion, into the interpolation transform, which within the step only
//      widens the body's broadphase box to the swept volume (m_useContinuous) and, after it,
//      feeds motion-state interpolation;
//   2. createPredictiveContacts, into a local that only bodies with a CCD threshold use;
//   3. integrateTransforms: the step itself.
// Here (1) keeps the rotation and moves the origin by v dt for bodies without a motion state
// (the swept box differs by |w| dt times the box's half-diagonal, under a millimetre at 10 rad/s
// and 1 kHz, against the 2 cm contact threshold every box is widened by), and (2) runs only for
// bodies with a CCD threshold. Bodies with a motion state or CCD get Bullet's own code. Damping
// (a pow per body) is applied only to bodies that have any. (3), the physics, is Bullet's.
//
// And the solver is handed only the islands it has something to solve in. Bullet passes every
// body to btSequentialImpulseConstraintSolver, which for a body in no contact and no constraint
// copies it into a solver body (initSolverBody), adds the applied force and torque and the
// gyroscopic term as impulses, iterates over nothing and writes the velocities back: the body's
// whole step of velocity, and most of a swarm in flight. Here such an island's bodies get that
// update directly, with the solver's operations in its order (the same bits); islands with
// contacts or constraints are batched for the solver exactly as Bullet batches them (a batch is
// closed by its count of manifolds and constraints, which the bodies left out do not change).
#pragma once

#include <memory>

#include <btBulletDynamicsCommon.h>

namespace dronesim {

class FlightDynamicsWorld : public btDiscreteDynamicsWorld {
 public:
  FlightDynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btConstraintSolver* solver,
                      btCollisionConfiguration* config);
  ~FlightDynamicsWorld() override;

  /// The velocity update the sequential-impulse solver gives a body with nothing to solve:
  /// (v + 0) + F m^-1 dt and (w + 0) + tau I^-1 dt plus the gyroscopic impulse of its flags.
  static void step_free_body(btRigidBody& body, const btContactSolverInfo& info);

 protected:
  void predictUnconstraintMotion(btScalar dt) override;
  void createPredictiveContacts(btScalar dt) override;
  void solveConstraints(btContactSolverInfo& info) override;

 private:
  class Islands;
  btAlignedObjectArray<btRigidBody*> ccd_bodies_;  ///< this step's bodies with a CCD threshold (reused)
  std::unique_ptr<Islands> islands_;               ///< the island callback (its batch arrays reused)
};

}  // namespace dronesim
