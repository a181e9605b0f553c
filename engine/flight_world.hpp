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
#pragma once

#include <btBulletDynamicsCommon.h>

namespace dronesim {

class FlightDynamicsWorld : public btDiscreteDynamicsWorld {
 public:
  using btDiscreteDynamicsWorld::btDiscreteDynamicsWorld;

 protected:
  void predictUnconstraintMotion(btScalar dt) override;
  void createPredictiveContacts(btScalar dt) override;

 private:
  btAlignedObjectArray<btRigidBody*> ccd_bodies_;  ///< this step's bodies with a CCD threshold (reused)
};

}  // namespace dronesim
