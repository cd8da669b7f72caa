// Analytic derivatives against central finite differences on the manifold.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "robots.hpp"

namespace qd = quadmpc::dynamics;
using quadmpc::test::randomVector;
using quadmpc::test::relativeError;

namespace {

constexpr double kStep = 1e-6;
constexpr double kTolerance = 1e-6;

// Central differences of f(q ⊕ ε·e_k) and of f(v + ε·e_k), column by column.
template <typename F>
qd::MatrixX fdWrtQ(const qd::Model& model, const qd::VectorX& q, F f) {
  const int n = static_cast<int>(f(q).size());
  qd::MatrixX out(n, model.nv);
  qd::VectorX qp(model.nq), qm(model.nq);
  for (int k = 0; k < model.nv; ++k) {
    qd::VectorX e = qd::VectorX::Zero(model.nv);
    e[k] = kStep;
    qd::integrate(model, q, e, qp);
    qd::integrate(model, q, -e, qm);
    out.col(k) = (f(qp) - f(qm)) / (2 * kStep);
  }
  return out;
}

template <typename F>
qd::MatrixX fdWrtVector(const qd::VectorX& x, F f) {
  const int n = static_cast<int>(f(x).size());
  qd::MatrixX out(n, x.size());
  for (int k = 0; k < x.size(); ++k) {
    qd::VectorX xp = x, xm = x;
    xp[k] += kStep;
    xm[k] -= kStep;
    out.col(k) = (f(xp) - f(xm)) / (2 * kStep);
  }
  return out;
}

class DerivativesOnRobots : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    model = GetParam() == "q12" ? quadmpc::test::loadQ12() : quadmpc::test::loadArm7();
    model.armature.tail(model.nj()).setConstant(0.01);
  }
  qd::Model model;
};

TEST_P(DerivativesOnRobots, RneaDerivativesMatchFiniteDifferences) {
  qd::Data data(model), d(model);
  std::mt19937 rng(40);
  for (int trial = 0; trial < 3; ++trial) {
    const qd::VectorX q = qd::randomConfiguration(model, rng);
    const qd::VectorX v = randomVector(model.nv, rng, 2.0);
    const qd::VectorX a = randomVector(model.nv, rng, 5.0);
    qd::computeRNEADerivatives(model, data, q, v, a);
    const qd::VectorX tau = qd::rnea(model, d, q, v, a);
    EXPECT_LT(relativeError(data.tau, tau), 1e-12);
    const qd::MatrixX fq = fdWrtQ(
        model, q, [&](const qd::VectorX& x) { return qd::VectorX(qd::rnea(model, d, x, v, a)); });
    const qd::MatrixX fv = fdWrtVector(
        v, [&](const qd::VectorX& x) { return qd::VectorX(qd::rnea(model, d, q, x, a)); });
    EXPECT_LT(relativeError(qd::MatrixX(data.dtau_dq()), fq), kTolerance);
    EXPECT_LT(relativeError(qd::MatrixX(data.dtau_dv()), fv), kTolerance);
    EXPECT_LT(relativeError(data.M, qd::MatrixX(qd::crba(model, d, q))), 1e-12);
  }
}

TEST_P(DerivativesOnRobots, RneaDerivativesWithExternalForcesMatchFiniteDifferences) {
  qd::Data data(model), d(model);
  std::mt19937 rng(41);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 2.0);
  const qd::VectorX a = randomVector(model.nv, rng, 5.0);
  std::vector<qd::Force> fext(model.nbodies());
  for (auto& f : fext) f = randomVector(6, rng, 20.0);
  qd::computeRNEADerivatives(model, data, q, v, a, fext);
  const qd::MatrixX fq = fdWrtQ(model, q, [&](const qd::VectorX& x) {
    return qd::VectorX(qd::rnea(model, d, x, v, a, fext));
  });
  const qd::MatrixX fv = fdWrtVector(
      v, [&](const qd::VectorX& x) { return qd::VectorX(qd::rnea(model, d, q, x, a, fext)); });
  EXPECT_LT(relativeError(data.tau, qd::VectorX(qd::rnea(model, d, q, v, a, fext))), 1e-12);
  EXPECT_LT(relativeError(qd::MatrixX(data.dtau_dq()), fq), kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.dtau_dv()), fv), kTolerance);
}

TEST_P(DerivativesOnRobots, AbaDerivativesMatchFiniteDifferences) {
  qd::Data data(model), d(model);
  std::mt19937 rng(42);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 2.0);
  const qd::VectorX tau = randomVector(model.nv, rng, 10.0);
  qd::computeABADerivatives(model, data, q, v, tau);
  EXPECT_LT(relativeError(data.ddq, qd::VectorX(qd::aba(model, d, q, v, tau))), 1e-12);
  auto f_q = [&](const qd::VectorX& x) { return qd::VectorX(qd::aba(model, d, x, v, tau)); };
  auto f_v = [&](const qd::VectorX& x) { return qd::VectorX(qd::aba(model, d, q, x, tau)); };
  auto f_t = [&](const qd::VectorX& x) { return qd::VectorX(qd::aba(model, d, q, v, x)); };
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dq()), fdWrtQ(model, q, f_q)), kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dv()), fdWrtVector(v, f_v)), kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dtau), fdWrtVector(tau, f_t)), kTolerance);
}

INSTANTIATE_TEST_SUITE_P(Robots, DerivativesOnRobots, ::testing::Values("q12", "arm7"));

// The world passes build each body's Coriolis operator B(Y, v) = Y·[v×] - [v×*]·Y + [(Y·v)×̄]
// in closed form (its left columns vanish) and sum it over subtrees: against the definition,
// from the body inertias and velocities the same call leaves behind.
TEST_P(DerivativesOnRobots, CoriolisOperatorsMatchTheirDefinition) {
  qd::Data data(model);
  std::mt19937 rng(48);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 2.0);
  const qd::VectorX a = randomVector(model.nv, rng, 2.0);
  qd::computeRNEADerivatives(model, data, q, v, a);
  std::vector<qd::Matrix6> expected(model.nbodies(), qd::Matrix6::Zero());
  for (int i = model.nbodies() - 1; i >= 0; --i) {
    const qd::Matrix6& Y = data.oY[i];
    const qd::Matrix6 YX = Y * qd::motionCrossMatrix(data.ov[i]);
    expected[i] += YX - qd::forceCrossMatrix(data.ov[i]) * Y +
                   qd::forceCrossBarMatrix(qd::Force(Y * data.ov[i]));
    EXPECT_LT(relativeError(data.oBcrb[i], expected[i]), 1e-12) << model.bodies[i].name;
    const int parent = model.bodies[i].parent;
    if (parent >= 0) expected[parent] += expected[i];
  }
}

struct ContactCase {
  qd::ReferenceFrame frame;
  double kp, kd;
  int feet;
};

class ContactDerivatives : public ::testing::TestWithParam<ContactCase> {};

TEST_P(ContactDerivatives, MatchFiniteDifferences) {
  const ContactCase cc = GetParam();
  qd::Model model = quadmpc::test::loadQ12();
  model.armature.tail(model.nj()).setConstant(0.01);
  qd::Data data(model), d(model);
  std::mt19937 rng(43);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 1.5);
  qd::VectorX tau = randomVector(model.nv, rng, 10.0);
  tau.head<6>().setZero();
  qd::ContactSet set;
  set.frame = cc.frame;
  set.kp = cc.kp;
  set.kd = cc.kd;
  const char* feet[] = {"FL_foot", "RR_foot", "FR_foot", "RL_foot"};
  qd::forwardKinematics(model, d, q);
  qd::updateFramePlacements(model, d);
  for (int c = 0; c < cc.feet; ++c) {
    const int f = model.frameId(feet[c]);
    set.add(f, d.oMf[f].p + randomVector(3, rng, 0.03));
  }
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, set);
  const int nr = set.rows();
  qd::contactDynamics(model, d, q, v, tau, set);
  EXPECT_LT(relativeError(data.ddq, d.ddq), 1e-12);
  // a and λ stacked, as one function of each argument.
  auto stacked = [&](const qd::VectorX& qq, const qd::VectorX& vv, const qd::VectorX& tt) {
    qd::contactDynamics(model, d, qq, vv, tt, set);
    qd::VectorX out(model.nv + nr);
    out << d.ddq, d.lambda;
    return out;
  };
  const qd::MatrixX fq = fdWrtQ(model, q, [&](const qd::VectorX& x) { return stacked(x, v, tau); });
  const qd::MatrixX fv = fdWrtVector(v, [&](const qd::VectorX& x) { return stacked(q, x, tau); });
  const qd::MatrixX ft = fdWrtVector(tau, [&](const qd::VectorX& x) { return stacked(q, v, x); });
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dq()), qd::MatrixX(fq.topRows(model.nv))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dv()), qd::MatrixX(fv.topRows(model.nv))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dtau), qd::MatrixX(ft.topRows(model.nv))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.dlambda_dx.topLeftCorner(nr, model.nv)),
                          qd::MatrixX(fq.bottomRows(nr))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.dlambda_dx.topRightCorner(nr, model.nv)),
                          qd::MatrixX(fv.bottomRows(nr))),
            kTolerance);
  EXPECT_LT(
      relativeError(qd::MatrixX(data.dlambda_dtau.topRows(nr)), qd::MatrixX(ft.bottomRows(nr))),
      kTolerance);
}

// The branch-sparse KKT solve (Schur complement on the contact rows, J applied along the feet's
// paths, LTDL row solves) against a dense LU of [M Jᵀ; J 0] on the same right-hand sides, which
// the call leaves in data.dtau_dx (∂ of RNEA - Jᵀλ) and data.dgamma_dx (∂ of J·a + γ).
TEST_P(ContactDerivatives, SolveTheKktSystemAsADenseFactorizationDoes) {
  const ContactCase cc = GetParam();
  qd::Model model = quadmpc::test::loadQ12();
  model.armature.tail(model.nj()).setConstant(0.01);
  qd::Data data(model);
  std::mt19937 rng(47);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 1.5);
  const qd::VectorX tau = randomVector(model.nv, rng, 10.0);
  qd::ContactSet set;
  set.frame = cc.frame;
  set.kp = cc.kp;
  set.kd = cc.kd;
  const char* feet[] = {"RL_foot", "FR_foot", "FL_foot", "RR_foot"};
  for (int c = 0; c < cc.feet; ++c) set.add(model.frameId(feet[c]), randomVector(3, rng, 0.3));
  for (const int first_tau_column : {0, 6}) {
    qd::computeContactDynamicsDerivatives(model, data, q, v, tau, set, first_tau_column);
    const int nv = model.nv, nr = set.rows(), nt = nv - first_tau_column;
    qd::MatrixX K = qd::MatrixX::Zero(nv + nr, nv + nr);
    K.topLeftCorner(nv, nv) = data.M;
    K.topRightCorner(nv, nr) = data.Jc.topRows(nr).transpose();
    K.bottomLeftCorner(nr, nv) = data.Jc.topRows(nr);
    const Eigen::PartialPivLU<qd::MatrixX> lu(K);
    // x: [∂a; -∂λ] = -K⁻¹·[∂(RNEA - Jᵀλ); ∂(J·a + γ)].
    qd::MatrixX rhs(nv + nr, 2 * nv);
    rhs << data.dtau_dx, data.dgamma_dx.topRows(nr);
    const qd::MatrixX sol = lu.solve(-rhs);
    EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dx), qd::MatrixX(sol.topRows(nv))), 1e-10);
    EXPECT_LT(
        relativeError(qd::MatrixX(data.dlambda_dx.topRows(nr)), qd::MatrixX(-sol.bottomRows(nr))),
        1e-10);
    // τ: [∂a; -∂λ] = K⁻¹·[I; 0], for the columns asked for.
    qd::MatrixX rhs_tau = qd::MatrixX::Zero(nv + nr, nt);
    rhs_tau.block(first_tau_column, 0, nt, nt).setIdentity();
    const qd::MatrixX sol_tau = lu.solve(rhs_tau);
    EXPECT_LT(
        relativeError(qd::MatrixX(data.ddq_dtau.rightCols(nt)), qd::MatrixX(sol_tau.topRows(nv))),
        1e-10);
    EXPECT_LT(relativeError(qd::MatrixX(data.dlambda_dtau.topRightCorner(nr, nt)),
                            qd::MatrixX(-sol_tau.bottomRows(nr))),
              1e-10);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Contacts, ContactDerivatives,
    ::testing::Values(ContactCase{qd::ReferenceFrame::LocalWorldAligned, 0.0, 0.0, 4},
                      ContactCase{qd::ReferenceFrame::LocalWorldAligned, 40.0, 8.0, 4},
                      ContactCase{qd::ReferenceFrame::Local, 0.0, 0.0, 4},
                      ContactCase{qd::ReferenceFrame::Local, 40.0, 8.0, 2},
                      ContactCase{qd::ReferenceFrame::LocalWorldAligned, 0.0, 50.0, 1}));

}  // namespace

namespace {

class ImpulseDerivatives : public ::testing::TestWithParam<std::pair<qd::ReferenceFrame, double>> {
};

TEST_P(ImpulseDerivatives, MatchFiniteDifferences) {
  const auto [frame, restitution] = GetParam();
  qd::Model model = quadmpc::test::loadQ12();
  model.armature.tail(model.nj()).setConstant(0.01);
  qd::Data data(model), d(model);
  std::mt19937 rng(44);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 1.5);
  qd::ContactSet set;
  set.frame = frame;
  set.add(model.frameId("FL_foot"));
  set.add(model.frameId("RR_foot"));
  const int nr = set.rows();
  qd::computeImpulseDynamicsDerivatives(model, data, q, v, set, restitution);
  auto stacked = [&](const qd::VectorX& qq, const qd::VectorX& vv) {
    qd::impulseDynamics(model, d, qq, vv, set, restitution);
    qd::VectorX out(model.nv + nr);
    out << d.ddq, d.lambda;
    return out;
  };
  EXPECT_LT(relativeError(data.ddq, qd::VectorX(stacked(q, v).head(model.nv))), 1e-12);
  const qd::MatrixX fq = fdWrtQ(model, q, [&](const qd::VectorX& x) { return stacked(x, v); });
  const qd::MatrixX fv = fdWrtVector(v, [&](const qd::VectorX& x) { return stacked(q, x); });
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dq()), qd::MatrixX(fq.topRows(model.nv))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.ddq_dv()), qd::MatrixX(fv.topRows(model.nv))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.dlambda_dx.topLeftCorner(nr, model.nv)),
                          qd::MatrixX(fq.bottomRows(nr))),
            kTolerance);
  EXPECT_LT(relativeError(qd::MatrixX(data.dlambda_dx.topRightCorner(nr, model.nv)),
                          qd::MatrixX(fv.bottomRows(nr))),
            kTolerance);
}

INSTANTIATE_TEST_SUITE_P(
    Impulses, ImpulseDerivatives,
    ::testing::Values(std::make_pair(qd::ReferenceFrame::LocalWorldAligned, 0.0),
                      std::make_pair(qd::ReferenceFrame::Local, 0.0),
                      std::make_pair(qd::ReferenceFrame::LocalWorldAligned, 0.3)));

class FramePointDerivatives : public ::testing::TestWithParam<qd::ReferenceFrame> {};

TEST_P(FramePointDerivatives, VelocityAndAccelerationMatchFiniteDifferences) {
  const qd::ReferenceFrame rf = GetParam();
  const qd::Model model = quadmpc::test::loadQ12();
  qd::Data data(model), d(model);
  std::mt19937 rng(45);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 1.5);
  const qd::VectorX a = randomVector(model.nv, rng, 4.0);
  for (const char* name : {"FR_foot", "trunk", "RL_calf"}) {
    const int f = model.frameId(name);
    qd::computeForwardKinematicsDerivatives(model, data, q, v, a);
    qd::RowMatrixX dvel(3, 2 * model.nv), dacc(3, 2 * model.nv);
    qd::getFramePointVelocityDerivatives(model, data, f, rf, dvel);
    qd::getFramePointAccelerationDerivatives(model, data, f, rf, dacc);
    auto point = [&](const qd::VectorX& qq, const qd::VectorX& vv) {
      qd::forwardKinematics(model, d, qq, vv, a);
      qd::updateFramePlacements(model, d);
      qd::VectorX out(6);
      out << qd::frameVelocity(model, d, f, rf).head<3>(),
          qd::frameClassicalAcceleration(model, d, f, rf).head<3>();
      return out;
    };
    const qd::MatrixX fq = fdWrtQ(model, q, [&](const qd::VectorX& x) { return point(x, v); });
    const qd::MatrixX fv = fdWrtVector(v, [&](const qd::VectorX& x) { return point(q, x); });
    qd::MatrixX fd(6, 2 * model.nv);
    fd << fq, fv;
    EXPECT_LT(relativeError(qd::MatrixX(dvel), qd::MatrixX(fd.topRows(3))), kTolerance) << name;
    EXPECT_LT(relativeError(qd::MatrixX(dacc), qd::MatrixX(fd.bottomRows(3))), kTolerance) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Frames, FramePointDerivatives,
                         ::testing::Values(qd::ReferenceFrame::LocalWorldAligned,
                                           qd::ReferenceFrame::Local));

}  // namespace

namespace {

TEST(ContactDerivativesActuatedColumns, MatchTheFullComputation) {
  const qd::Model model = quadmpc::test::loadQ12();
  qd::Data full(model), joints(model);
  std::mt19937 rng(46);
  const qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = randomVector(model.nv, rng, 1.0);
  const qd::VectorX tau = randomVector(model.nv, rng, 5.0);
  qd::ContactSet set;
  set.kd = 20.0;
  set.add(model.frameId("FL_foot"));
  set.add(model.frameId("RR_foot"));
  qd::computeContactDynamicsDerivatives(model, full, q, v, tau, set);
  qd::computeContactDynamicsDerivatives(model, joints, q, v, tau, set, 6);
  const int nr = set.rows();
  EXPECT_LT((full.ddq_dtau.rightCols(12) - joints.ddq_dtau.rightCols(12)).norm(),
            1e-12 * full.ddq_dtau.norm());
  EXPECT_LT((full.dlambda_dtau.topRightCorner(nr, 12) - joints.dlambda_dtau.topRightCorner(nr, 12))
                .norm(),
            1e-12 * full.dlambda_dtau.topRows(nr).norm());
  EXPECT_LT((full.ddq_dx - joints.ddq_dx).norm(), 1e-12 * full.ddq_dx.norm());
}

}  // namespace
