// Rigid-body algorithms checked against each other and against finite differences: every
// identity here fails if one algorithm is wrong in a way the others are not.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "robots.hpp"

namespace qd = quadmpc::dynamics;
using quadmpc::test::randomVector;
using quadmpc::test::relativeError;

namespace {

class AlgorithmsOnRobots : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = GetParam() == "q12" ? quadmpc::test::loadQ12() : quadmpc::test::loadArm7();
  }
  struct State {
    qd::VectorX q, v, tau;
  };
  State randomState(std::mt19937& rng) const {
    return {qd::randomConfiguration(model, rng), randomVector(model.nv, rng, 2.0),
            randomVector(model.nv, rng, 10.0)};
  }
  qd::Model model;
};

TEST_P(AlgorithmsOnRobots, MassMatrixIsSymmetricPositiveDefinite) {
  qd::Data data(model);
  std::mt19937 rng(10);
  for (int trial = 0; trial < 10; ++trial) {
    const qd::MatrixX M = qd::crba(model, data, qd::randomConfiguration(model, rng));
    EXPECT_LT((M - M.transpose()).norm(), 1e-12 * M.norm());
    Eigen::SelfAdjointEigenSolver<qd::MatrixX> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

TEST_P(AlgorithmsOnRobots, MassMatrixColumnsAreRneaResponsesToUnitAccelerations) {
  qd::Data data(model);
  std::mt19937 rng(11);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX zero = qd::VectorX::Zero(model.nv);
  const qd::MatrixX M = qd::crba(model, data, q);
  const qd::VectorX g = qd::computeGeneralizedGravity(model, data, q);
  for (int k = 0; k < model.nv; ++k) {
    qd::VectorX e = zero;
    e[k] = 1.0;
    const qd::VectorX col = qd::rnea(model, data, q, zero, e) - g;
    EXPECT_LT(relativeError(col, M.col(k)), 1e-12) << "column " << k;
  }
}

TEST_P(AlgorithmsOnRobots, AbaInvertsRneaAndTheMassMatrix) {
  qd::Data data(model);
  std::mt19937 rng(12);
  for (int trial = 0; trial < 10; ++trial) {
    const State s = randomState(rng);
    const qd::VectorX ddq = qd::aba(model, data, s.q, s.v, s.tau);
    const qd::VectorX tau_back = qd::rnea(model, data, s.q, s.v, ddq);
    EXPECT_LT(relativeError(tau_back, s.tau), 1e-10);
    const qd::MatrixX M = qd::crba(model, data, s.q);
    const qd::VectorX h = qd::nonLinearEffects(model, data, s.q, s.v);
    EXPECT_LT(relativeError(M * ddq + h, s.tau), 1e-10);
  }
}

TEST_P(AlgorithmsOnRobots, LtdlFactorizationSolvesAndInverts) {
  qd::Data data(model);
  std::mt19937 rng(13);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::MatrixX M = qd::crba(model, data, q);
  qd::factorizeMassMatrix(model, data);
  const qd::MatrixX Minv = qd::computeMinverse(model, data);
  EXPECT_LT((M * Minv - qd::MatrixX::Identity(model.nv, model.nv)).norm(), 1e-10);
  qd::MatrixX B = qd::MatrixX::Random(model.nv, 3);
  qd::MatrixX X = B;
  qd::solveMassMatrix(model, data, X);
  EXPECT_LT(relativeError(M * X, B), 1e-11);
}

// The row-major solve is built from register-blocked sweeps of 16, 12, 8 and 4 columns plus a
// scalar tail: every width from 1 to 40 takes another mix of them. The reference is a dense
// solve that knows nothing of the tree.
TEST_P(AlgorithmsOnRobots, RowSolvesMatchADenseSolveAtEveryWidth) {
  qd::Data data(model);
  std::mt19937 rng(14);
  model.armature.tail(model.nj()).setConstant(0.02);
  const qd::MatrixX M = qd::crba(model, data, qd::randomConfiguration(model, rng));
  qd::factorizeMassMatrix(model, data);
  const Eigen::LDLT<qd::MatrixX> dense(M);
  for (int width = 1; width <= 40; ++width) {
    const qd::RowMatrixX B = qd::RowMatrixX::Random(model.nv, width);
    qd::RowMatrixX X = B;
    qd::solveMassMatrixRows(model, data, X);
    EXPECT_LT(relativeError(qd::MatrixX(X), qd::MatrixX(dense.solve(qd::MatrixX(B)))), 1e-11)
        << "width " << width;
  }
}

// Mfactor: L (unit, strict lower triangle) and D (diagonal) with M = Lᵀ·D·L, non-zero only
// between ancestors, and D_k·L(k, i) mirrored into the upper triangle for the row solves.
TEST_P(AlgorithmsOnRobots, LtdlFactorHoldsLAndDAndTheScaledMirror) {
  qd::Data data(model);
  std::mt19937 rng(15);
  const qd::MatrixX M = qd::crba(model, data, qd::randomConfiguration(model, rng));
  qd::factorizeMassMatrix(model, data);
  const qd::MatrixX& H = data.Mfactor;
  qd::MatrixX L = H.triangularView<Eigen::StrictlyLower>();
  L.diagonal().setOnes();
  const qd::MatrixX D = H.diagonal().asDiagonal();
  EXPECT_LT(relativeError(qd::MatrixX(L.transpose() * D * L), M), 1e-12);
  for (int k = 0; k < model.nv; ++k) {
    for (int i = 0; i < k; ++i) {
      bool ancestor = false;
      for (int j = model.dof_parent[k]; j >= 0; j = model.dof_parent[j]) ancestor |= j == i;
      if (ancestor) {
        EXPECT_NEAR(H(i, k), H(k, k) * H(k, i), 1e-12 * std::abs(H(k, k))) << i << ", " << k;
      } else {
        EXPECT_EQ(H(k, i), 0.0) << k << ", " << i;
      }
    }
  }
}

TEST_P(AlgorithmsOnRobots, ArmatureAddsToTheDiagonalEverywhere) {
  qd::Model with = model;
  std::mt19937 rng(14);
  with.armature.tail(model.nj()).setConstant(0.02);
  qd::Data data(with), plain(model);
  const State s = randomState(rng);
  const qd::MatrixX M = qd::crba(with, data, s.q);
  const qd::MatrixX M0 = qd::crba(model, plain, s.q);
  EXPECT_LT(relativeError(qd::MatrixX(M - M0), qd::MatrixX(with.armature.asDiagonal())), 1e-14);
  const qd::VectorX ddq = qd::aba(with, data, s.q, s.v, s.tau);
  const qd::VectorX h = qd::nonLinearEffects(with, data, s.q, s.v);
  EXPECT_LT(relativeError(M * ddq + h, s.tau), 1e-10);
  EXPECT_LT(relativeError(qd::rnea(with, data, s.q, s.v, ddq), s.tau), 1e-10);
}

TEST_P(AlgorithmsOnRobots, FrameJacobiansMatchFiniteDifferencesOfPlacements) {
  qd::Data data(model);
  std::mt19937 rng(15);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  qd::computeJointJacobians(model, data, q);
  qd::updateFramePlacements(model, data);
  const double h = 1e-6;
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    qd::Matrix6X J(6, model.nv), Jw(6, model.nv), Jlwa(6, model.nv);
    qd::getFrameJacobian(model, data, f, qd::ReferenceFrame::Local, J);
    qd::getFrameJacobian(model, data, f, qd::ReferenceFrame::World, Jw);
    qd::getFrameJacobian(model, data, f, qd::ReferenceFrame::LocalWorldAligned, Jlwa);
    const qd::SE3 oMf = data.oMf[f];
    qd::Matrix6X fd(6, model.nv);
    qd::Data d2(model);
    qd::VectorX qp(model.nq), qm(model.nq);
    for (int k = 0; k < model.nv; ++k) {
      qd::VectorX e = qd::VectorX::Zero(model.nv);
      e[k] = h;
      qd::integrate(model, q, e, qp);
      qd::integrate(model, q, -e, qm);
      qd::forwardKinematics(model, d2, qp);
      const qd::SE3 Mp = qd::updateFramePlacement(model, d2, f);
      qd::forwardKinematics(model, d2, qm);
      const qd::SE3 Mm = qd::updateFramePlacement(model, d2, f);
      // Local twist: log(oMf⁻¹·M(q ⊕ e)).
      fd.col(k) = (qd::log6(oMf.inverse() * Mp) - qd::log6(oMf.inverse() * Mm)) / (2 * h);
    }
    EXPECT_LT(relativeError(J, fd), 1e-6) << model.frames[f].name;
    EXPECT_LT(relativeError(Jw, qd::Matrix6X(oMf.toActionMatrix() * J)), 1e-12);
    qd::SE3 rot{oMf.R, qd::Vector3::Zero()};
    EXPECT_LT(relativeError(Jlwa, qd::Matrix6X(rot.toActionMatrix() * J)), 1e-12);
    qd::Matrix3X Jt(3, model.nv);
    qd::getFrameTranslationJacobian(model, data, f, qd::ReferenceFrame::LocalWorldAligned, Jt);
    EXPECT_LT(relativeError(Jt, qd::Matrix3X(Jlwa.topRows<3>())), 1e-14);
  }
}

TEST_P(AlgorithmsOnRobots, FrameVelocityAndClassicalAccelerationMatchJacobians) {
  qd::Data data(model), d2(model);
  std::mt19937 rng(16);
  const State s = randomState(rng);
  const qd::VectorX a = randomVector(model.nv, rng, 3.0);
  const int f = static_cast<int>(model.frames.size()) - 1;  // a leaf frame
  qd::computeJointJacobians(model, data, s.q);
  qd::forwardKinematics(model, data, s.q, s.v, a);
  qd::updateFramePlacements(model, data);
  qd::Matrix6X J(6, model.nv);
  qd::getFrameJacobian(model, data, f, qd::ReferenceFrame::LocalWorldAligned, J);
  const qd::Motion vel = qd::frameVelocity(model, data, f, qd::ReferenceFrame::LocalWorldAligned);
  EXPECT_LT(relativeError(vel, qd::Motion(J * s.v)), 1e-12);
  // The frame origin's world position p(t) along q(t) = q ⊕ (v t + a t²/2): p̈(0) is the
  // classical acceleration.
  const double h = 1e-4;
  auto position = [&](double t) {
    qd::VectorX qt(model.nq);
    qd::integrate(model, s.q, s.v * t + 0.5 * a * t * t, qt);
    qd::forwardKinematics(model, d2, qt);
    return qd::Vector3(qd::updateFramePlacement(model, d2, f).p);
  };
  const qd::Vector3 fd = (position(h) - 2.0 * position(0.0) + position(-h)) / (h * h);
  const qd::Motion acc =
      qd::frameClassicalAcceleration(model, data, f, qd::ReferenceFrame::LocalWorldAligned);
  // Along the integrated curve the base moves with a constant body twist per step, which is
  // the exponential curve whose second derivative the classical acceleration describes.
  EXPECT_LT(relativeError(acc.head<3>().eval(), fd), 1e-5);
}

TEST_P(AlgorithmsOnRobots, CenterOfMassJacobianMatchesFiniteDifferences) {
  qd::Data data(model), d2(model);
  std::mt19937 rng(17);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::Matrix3X Jcom = qd::jacobianCenterOfMass(model, data, q);
  EXPECT_NEAR(data.mass, qd::totalMass(model), 1e-12);
  const double h = 1e-6;
  qd::Matrix3X fd(3, model.nv);
  qd::VectorX qp(model.nq), qm(model.nq);
  for (int k = 0; k < model.nv; ++k) {
    qd::VectorX e = qd::VectorX::Zero(model.nv);
    e[k] = h;
    qd::integrate(model, q, e, qp);
    qd::integrate(model, q, -e, qm);
    const qd::Vector3 cp = qd::centerOfMass(model, d2, qp);
    const qd::Vector3 cm = qd::centerOfMass(model, d2, qm);
    fd.col(k) = (cp - cm) / (2 * h);
  }
  EXPECT_LT(relativeError(Jcom, fd), 1e-7);
}

TEST_P(AlgorithmsOnRobots, GravityTorqueIsTheGradientOfPotentialEnergy) {
  qd::Data data(model), d2(model);
  std::mt19937 rng(18);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX g = qd::computeGeneralizedGravity(model, data, q);
  const double mass = qd::totalMass(model), h = 1e-6;
  qd::VectorX fd(model.nv), qp(model.nq), qm(model.nq);
  for (int k = 0; k < model.nv; ++k) {
    qd::VectorX e = qd::VectorX::Zero(model.nv);
    e[k] = h;
    qd::integrate(model, q, e, qp);
    qd::integrate(model, q, -e, qm);
    const double Up = -mass * model.gravity.dot(qd::centerOfMass(model, d2, qp));
    const double Um = -mass * model.gravity.dot(qd::centerOfMass(model, d2, qm));
    fd[k] = (Up - Um) / (2 * h);
  }
  EXPECT_LT(relativeError(g, fd), 1e-7);
}

TEST_P(AlgorithmsOnRobots, PassiveRolloutWithoutGravityConservesEnergy) {
  qd::Model m = model;
  m.gravity.setZero();
  qd::Data data(m);
  std::mt19937 rng(19);
  qd::VectorX q = qd::randomConfiguration(m, rng);
  qd::VectorX v = randomVector(m.nv, rng, 1.0);
  const qd::VectorX zero = qd::VectorX::Zero(m.nv);
  auto energy = [&](const qd::VectorX& qq, const qd::VectorX& vv) {
    return 0.5 * vv.dot(qd::crba(m, data, qq) * vv);
  };
  const double e0 = energy(q, v);
  // Classical RK4 on (q, v) with the manifold's integrate: energy drift is O(dt⁴).
  const double dt = 1e-3;
  qd::VectorX qt(m.nq);
  auto accel = [&](const qd::VectorX& qq, const qd::VectorX& vv) -> qd::VectorX {
    return qd::aba(m, data, qq, vv, zero);
  };
  for (int step = 0; step < 500; ++step) {
    const qd::VectorX k1v = accel(q, v);
    qd::integrate(m, q, v * (dt / 2), qt);
    const qd::VectorX v2 = v + k1v * (dt / 2);
    const qd::VectorX k2v = accel(qt, v2);
    qd::integrate(m, q, v2 * (dt / 2), qt);
    const qd::VectorX v3 = v + k2v * (dt / 2);
    const qd::VectorX k3v = accel(qt, v3);
    qd::integrate(m, q, v3 * dt, qt);
    const qd::VectorX v4 = v + k3v * dt;
    const qd::VectorX k4v = accel(qt, v4);
    qd::integrate(m, q, (v + 2 * v2 + 2 * v3 + v4) * (dt / 6), qt);
    q = qt;
    v += (k1v + 2 * k2v + 2 * k3v + k4v) * (dt / 6);
  }
  EXPECT_NEAR(energy(q, v), e0, 1e-6 * e0);
}

INSTANTIATE_TEST_SUITE_P(Robots, AlgorithmsOnRobots, ::testing::Values("q12", "arm7"));

}  // namespace
