#include "engine/flight_world.hpp"

namespace dronesim {

void FlightDynamicsWorld::predictUnconstraintMotion(btScalar dt) {
  const int n = m_nonStaticRigidBodies.size();
  for (int i = 0; i < n; ++i) {
    if (i + 4 < n) {
      // The pass reads a body's transform and velocity: asked for four bodies ahead (thousands of
      // bodies do not fit the caches).
      const btRigidBody* ahead = m_nonStaticRigidBodies[i + 4];
      __builtin_prefetch(&ahead->getWorldTransform());
      __builtin_prefetch(reinterpret_cast<const char*>(&ahead->getWorldTransform()) + 64);
      __builtin_prefetch(&ahead->getInterpolationWorldTransform());
      __builtin_prefetch(reinterpret_cast<const char*>(&ahead->getInterpolationWorldTransform()) + 64);
      __builtin_prefetch(&ahead->getLinearVelocity());
    }
    btRigidBody* body = m_nonStaticRigidBodies[i];
    if (body->isStaticOrKinematicObject()) continue;
    // applyDamping scales the velocities by (1 - d)^dt: exactly 1 when both dampings are 0.
    // (Its "additional damping" has no getter; no body of a World is built with it.)
    if (body->getLinearDamping() != 0.0 || body->getAngularDamping() != 0.0) {
      body->applyDamping(dt);
    }
    if (body->getMotionState() || body->getCcdSquareMotionThreshold() != 0.0) {
      body->predictIntegratedTransform(dt, body->getInterpolationWorldTransform());
    } else {
      const btTransform& T = body->getWorldTransform();
      body->setInterpolationWorldTransform(btTransform(T.getBasis(), T.getOrigin() + body->getLinearVelocity() * dt));
    }
  }
}

void FlightDynamicsWorld::createPredictiveContacts(btScalar dt) {
  releasePredictiveContacts();
  ccd_bodies_.resize(0);
  for (int i = 0; i < m_nonStaticRigidBodies.size(); ++i) {
    btRigidBody* body = m_nonStaticRigidBodies[i];
    if (body->getCcdSquareMotionThreshold() != 0.0) {
      ccd_bodies_.push_back(body);
    } else {
      body->setHitFraction(1.0);  // all Bullet's pass does for a body without CCD
    }
  }
  if (ccd_bodies_.size() > 0) createPredictiveContactsInternal(&ccd_bodies_[0], ccd_bodies_.size(), dt);
}

}  // namespace dronesim
