#include "engine/flight_world.hpp"

#include <BulletCollision/CollisionDispatch/btSimulationIslandManager.h>

namespace dronesim {

namespace {

/// The island of a constraint: its first body's, or its second's when the first is static.
int constraint_island(const btTypedConstraint* c) {
  const btCollisionObject& a = c->getRigidBodyA();
  const btCollisionObject& b = c->getRigidBodyB();
  return a.getIslandTag() >= 0 ? a.getIslandTag() : b.getIslandTag();
}

struct ByIsland {
  bool operator()(const btTypedConstraint* l, const btTypedConstraint* r) const { return constraint_island(l) < constraint_island(r); }
};

}  // namespace

/// btDiscreteDynamicsWorld's island callback (private to Bullet's source), less the islands with
/// nothing to solve: their bodies are stepped on the spot.
class FlightDynamicsWorld::Islands : public btSimulationIslandManager::IslandCallback {
 public:
  Islands(btConstraintSolver* solver, btDispatcher* dispatcher) : solver_(solver), dispatcher_(dispatcher) {}

  void setup(btContactSolverInfo* info, btTypedConstraint** sorted, int count, btIDebugDraw* draw) {
    info_ = info;
    sorted_ = sorted;
    count_ = count;
    draw_ = draw;
    bodies_.resize(0);
    manifolds_.resize(0);
    constraints_.resize(0);
  }

  void processIsland(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds, int num_manifolds,
                     int island) override {
    if (island < 0) {
      // Islands not split: everything at once, as Bullet does.
      solver_->solveGroup(bodies, num_bodies, manifolds, num_manifolds, count_ > 0 ? &sorted_[0] : nullptr, count_, *info_, draw_,
                          dispatcher_);
      return;
    }
    // This island's constraints: a run of the sorted list.
    btTypedConstraint** first = nullptr;
    int in_island = 0, i = 0;
    for (; i < count_; ++i) {
      if (constraint_island(sorted_[i]) == island) {
        first = &sorted_[i];
        break;
      }
    }
    for (; i < count_; ++i) {
      if (constraint_island(sorted_[i]) == island) ++in_island;
    }
    if (num_manifolds == 0 && in_island == 0 && all_dynamic(bodies, num_bodies)) {
      for (int k = 0; k < num_bodies; ++k) step_free_body(*btRigidBody::upcast(bodies[k]), *info_);
      return;
    }
    if (info_->m_minimumSolverBatchSize <= 1) {
      solver_->solveGroup(bodies, num_bodies, manifolds, num_manifolds, first, in_island, *info_, draw_, dispatcher_);
      return;
    }
    for (int k = 0; k < num_bodies; ++k) bodies_.push_back(bodies[k]);
    for (int k = 0; k < num_manifolds; ++k) manifolds_.push_back(manifolds[k]);
    for (int k = 0; k < in_island; ++k) constraints_.push_back(first[k]);
    if (constraints_.size() + manifolds_.size() > info_->m_minimumSolverBatchSize) solve_batch();
  }

  /// The batch gathered so far (called once more after the last island, as Bullet does).
  void solve_batch() {
    solver_->solveGroup(bodies_.size() ? &bodies_[0] : nullptr, bodies_.size(), manifolds_.size() ? &manifolds_[0] : nullptr,
                        manifolds_.size(), constraints_.size() ? &constraints_[0] : nullptr, constraints_.size(), *info_, draw_,
                        dispatcher_);
    bodies_.resize(0);
    manifolds_.resize(0);
    constraints_.resize(0);
  }

 private:
  /// Rigid bodies with mass only (what the solver makes solver bodies of and writes back).
  static bool all_dynamic(btCollisionObject** bodies, int n) {
    for (int k = 0; k < n; ++k) {
      const btRigidBody* b = btRigidBody::upcast(bodies[k]);
      if (!b || b->getInvMass() == 0.0) return false;
    }
    return true;
  }

  btConstraintSolver* solver_;
  btDispatcher* dispatcher_;
  btContactSolverInfo* info_ = nullptr;
  btTypedConstraint** sorted_ = nullptr;
  int count_ = 0;
  btIDebugDraw* draw_ = nullptr;
  btAlignedObjectArray<btCollisionObject*> bodies_;
  btAlignedObjectArray<btPersistentManifold*> manifolds_;
  btAlignedObjectArray<btTypedConstraint*> constraints_;
};

FlightDynamicsWorld::FlightDynamicsWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btConstraintSolver* solver,
                                         btCollisionConfiguration* config)
    : btDiscreteDynamicsWorld(dispatcher, broadphase, solver, config),
      islands_(std::make_unique<Islands>(m_constraintSolver, dispatcher)) {}

FlightDynamicsWorld::~FlightDynamicsWorld() = default;

void FlightDynamicsWorld::step_free_body(btRigidBody& body, const btContactSolverInfo& info) {
  // btSequentialImpulseConstraintSolver's convertBodies / initSolverBody, term for term.
  const btScalar dt = info.m_timeStep;
  const btVector3 force_impulse = body.getTotalForce() * body.getInvMass() * dt;
  btVector3 torque_impulse = body.getTotalTorque() * body.getInvInertiaTensorWorld() * dt;
  const int flags = body.getFlags();
  if (flags & BT_ENABLE_GYROSCOPIC_FORCE_EXPLICIT) {
    const btVector3 gyro = body.computeGyroscopicForceExplicit(info.m_maxGyroscopicForce);
    torque_impulse -= gyro * body.getInvInertiaTensorWorld() * dt;
  }
  if (flags & BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_WORLD) torque_impulse += body.computeGyroscopicImpulseImplicit_World(dt);
  if (flags & BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY) torque_impulse += body.computeGyroscopicImpulseImplicit_Body(dt);
  // writeBackBodies: the solver's velocity changes (none here: +0, which also turns a -0 into
  // +0 as the solver does), then the impulses; the transform it writes back is the body's own.
  const btVector3 none(0, 0, 0);
  body.setLinearVelocity(body.getLinearVelocity() + none + force_impulse);
  body.setAngularVelocity(body.getAngularVelocity() + none + torque_impulse);
  if (info.m_splitImpulse) body.setWorldTransform(btTransform(body.getWorldTransform()));
  body.setCompanionId(-1);
}

void FlightDynamicsWorld::solveConstraints(btContactSolverInfo& info) {
  // btDiscreteDynamicsWorld::solveConstraints with this world's island callback.
  m_sortedConstraints.resize(m_constraints.size());
  for (int i = 0; i < m_constraints.size(); ++i) m_sortedConstraints[i] = m_constraints[i];
  m_sortedConstraints.quickSort(ByIsland());
  btTypedConstraint** sorted = m_constraints.size() ? &m_sortedConstraints[0] : nullptr;
  islands_->setup(&info, sorted, m_sortedConstraints.size(), getDebugDrawer());
  m_constraintSolver->prepareSolve(getCollisionWorld()->getNumCollisionObjects(), getCollisionWorld()->getDispatcher()->getNumManifolds());
  m_islandManager->buildAndProcessIslands(getCollisionWorld()->getDispatcher(), getCollisionWorld(), islands_.get());
  islands_->solve_batch();
  m_constraintSolver->allSolved(info, m_debugDrawer);
}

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
