// After Data is built, no algorithm allocates: the solver calls them per knot per iteration.
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "robots.hpp"

namespace qd = quadmpc::dynamics;

TEST(DynamicsAllocation, NoAlgorithmAllocatesAfterDataIsBuilt) {
  const qd::Model model = quadmpc::test::loadQ12();
  qd::Data data(model);
  std::mt19937 rng(30);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = quadmpc::test::randomVector(model.nv, rng);
  const qd::VectorX tau = quadmpc::test::randomVector(model.nv, rng);
  qd::VectorX q_out(model.nq), v_out(model.nv);
  qd::MatrixX J(model.nv, model.nv);
  qd::Matrix6X Jf(6, model.nv);
  qd::ContactSet set;
  for (const char* foot : {"FL_foot", "FR_foot", "RL_foot", "RR_foot"}) {
    set.add(model.frameId(foot));
  }
  set.kd = 10.0;
  const int foot = model.frameId("RR_foot");
  qd::RowMatrixX d_point(3, 2 * model.nv);

  quadmpc::test::AllocationScope scope;
  qd::forwardKinematics(model, data, q, v, tau);
  qd::updateFramePlacements(model, data);
  qd::computeJointJacobians(model, data, q);
  qd::getFrameJacobian(model, data, foot, qd::ReferenceFrame::LocalWorldAligned, Jf);
  (void)qd::frameClassicalAcceleration(model, data, foot, qd::ReferenceFrame::Local);
  qd::rnea(model, data, q, v, tau);
  qd::nonLinearEffects(model, data, q, v);
  qd::computeGeneralizedGravity(model, data, q);
  qd::crba(model, data, q);
  qd::factorizeMassMatrix(model, data);
  qd::computeMinverse(model, data);
  qd::aba(model, data, q, v, tau);
  qd::jacobianCenterOfMass(model, data, q);
  qd::centerOfMass(model, data, q, v);
  qd::contactDynamics(model, data, q, v, tau, set);
  qd::impulseDynamics(model, data, q, v, set);
  qd::computeRNEADerivatives(model, data, q, v, tau);
  qd::computeABADerivatives(model, data, q, v, tau);
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, set);
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, set, 6);
  set.frame = qd::ReferenceFrame::Local;
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, set);
  qd::computeImpulseDynamicsDerivatives(model, data, q, v, set, 0.1);
  {
    quadmpc::test::AllocationScope inner;
    qd::computeForwardKinematicsDerivatives(model, data, q, v, tau);
    qd::getFramePointVelocityDerivatives(model, data, foot, qd::ReferenceFrame::Local, d_point);
    qd::getFramePointAccelerationDerivatives(model, data, foot, qd::ReferenceFrame::Local, d_point);
    EXPECT_EQ(inner.allocations(), 0u);
  }
  qd::integrate(model, q, v, q_out);
  qd::difference(model, q, q_out, v_out);
  qd::dIntegrate(model, q, v, J, qd::Argument::Second);
  qd::dDifference(model, q, q_out, J, qd::Argument::First);
  EXPECT_EQ(scope.allocations(), 0u);
}
