// The configuration manifold: inverse pairs, Lie-group Jacobians against finite differences.
#include <gtest/gtest.h>

#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/lie_group.hpp"
#include "robots.hpp"

namespace qd = quadmpc::dynamics;
using quadmpc::test::randomVector;
using quadmpc::test::relativeError;

namespace {

constexpr double kStep = 1e-6;

qd::Motion randomMotion(std::mt19937& rng, double scale) {
  return randomVector(6, rng, scale);
}

TEST(LieGroup, Exp6Log6AreInversesAtSmallAndLargeAngles) {
  std::mt19937 rng(1);
  for (double scale : {1e-9, 1e-5, 0.3, 1.5}) {
    for (int trial = 0; trial < 20; ++trial) {
      const qd::Motion nu = randomMotion(rng, scale);
      EXPECT_LT(relativeError(qd::log6(qd::exp6(nu)), nu), 1e-12) << "scale " << scale;
    }
  }
}

TEST(LieGroup, Exp3MatchesEigenAngleAxis) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const qd::Vector3 w = randomVector(3, rng, 2.0);
    const qd::Matrix3 expected = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    EXPECT_LT((qd::exp3(w) - expected).norm(), 1e-13);
  }
}

TEST(LieGroup, Jexp6IsTheRightJacobianOfExp6) {
  std::mt19937 rng(3);
  for (double scale : {1e-7, 0.2, 1.2}) {
    const qd::Motion nu = randomMotion(rng, scale);
    const qd::Matrix6 J = qd::jexp6(nu);
    qd::Matrix6 fd;
    const qd::SE3 M = qd::exp6(nu);
    for (int k = 0; k < 6; ++k) {
      qd::Motion d = qd::Motion::Zero();
      d[k] = kStep;
      const qd::Motion plus = qd::log6(M.inverse() * qd::exp6(nu + d));
      const qd::Motion minus = qd::log6(M.inverse() * qd::exp6(nu - d));
      fd.col(k) = (plus - minus) / (2 * kStep);
    }
    EXPECT_LT(relativeError(J, fd), 1e-7) << "scale " << scale;
    EXPECT_LT(relativeError(qd::jlog6(nu) * J, qd::Matrix6::Identity().eval()), 1e-12);
  }
}

class ConfigurationOnRobots : public ::testing::TestWithParam<std::string> {
 protected:
  qd::Model model() const {
    return GetParam() == "q12" ? quadmpc::test::loadQ12() : quadmpc::test::loadArm7();
  }
};

// Z-Y-X Euler angles: the yaw of Rz(a)·Ry(b)·Rx(c) is a, for any pitch short of ±90°.
TEST(Configuration, YawIsTheZYXEulerYaw) {
  for (double a : {-3.0, -1.2, 0.0, 0.4, 2.9}) {
    for (double b : {-1.2, 0.0, 0.7}) {
      for (double c : {-2.0, 0.0, 0.3}) {
        const Eigen::Quaterniond q = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(c, Eigen::Vector3d::UnitX());
        EXPECT_NEAR(qd::yawOf(q), a, 1e-12) << a << " " << b << " " << c;
      }
    }
  }
}

TEST_P(ConfigurationOnRobots, DifferenceUndoesIntegrate) {
  const qd::Model m = model();
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const qd::VectorX q = qd::randomConfiguration(m, rng);
    const qd::VectorX v = randomVector(m.nv, rng, 1.0);
    qd::VectorX q1(m.nq), v1(m.nv);
    qd::integrate(m, q, v, q1);
    qd::difference(m, q, q1, v1);
    EXPECT_LT(relativeError(v1, v), 1e-12);
  }
}

TEST_P(ConfigurationOnRobots, IntegrateAndDifferenceJacobiansMatchFiniteDifferences) {
  const qd::Model m = model();
  std::mt19937 rng(5);
  const int nv = m.nv;
  for (int trial = 0; trial < 5; ++trial) {
    const qd::VectorX q = qd::randomConfiguration(m, rng);
    const qd::VectorX q1 = qd::randomConfiguration(m, rng);
    const qd::VectorX v = randomVector(nv, rng, 0.8);
    qd::MatrixX Jq(nv, nv), Jv(nv, nv), J0(nv, nv), J1(nv, nv);
    qd::dIntegrate(m, q, v, Jq, qd::Argument::First);
    qd::dIntegrate(m, q, v, Jv, qd::Argument::Second);
    qd::dDifference(m, q, q1, J0, qd::Argument::First);
    qd::dDifference(m, q, q1, J1, qd::Argument::Second);
    qd::MatrixX fq(nv, nv), fv(nv, nv), f0(nv, nv), f1(nv, nv);
    qd::VectorX qa(m.nq), qb(m.nq), base(m.nq), dq(nv), da(nv), db(nv);
    qd::integrate(m, q, v, base);
    for (int k = 0; k < nv; ++k) {
      qd::VectorX e = qd::VectorX::Zero(nv);
      e[k] = kStep;
      // d/dq of integrate: perturb q on the manifold, compare outputs in base's tangent space.
      qd::integrate(m, q, e, qa);
      qd::integrate(m, q, -e, qb);
      qd::VectorX oa(m.nq), ob(m.nq);
      qd::integrate(m, qa, v, oa);
      qd::integrate(m, qb, v, ob);
      qd::difference(m, base, oa, da);
      qd::difference(m, base, ob, db);
      fq.col(k) = (da - db) / (2 * kStep);
      qd::integrate(m, q, v + e, oa);
      qd::integrate(m, q, v - e, ob);
      qd::difference(m, base, oa, da);
      qd::difference(m, base, ob, db);
      fv.col(k) = (da - db) / (2 * kStep);
      // d/dq0 and d/dq1 of difference.
      qd::difference(m, qa, q1, da);
      qd::difference(m, qb, q1, db);
      f0.col(k) = (da - db) / (2 * kStep);
      qd::integrate(m, q1, e, oa);
      qd::integrate(m, q1, -e, ob);
      qd::difference(m, q, oa, da);
      qd::difference(m, q, ob, db);
      f1.col(k) = (da - db) / (2 * kStep);
    }
    EXPECT_LT(relativeError(Jq, fq), 1e-6);
    EXPECT_LT(relativeError(Jv, fv), 1e-6);
    EXPECT_LT(relativeError(J0, f0), 1e-6);
    EXPECT_LT(relativeError(J1, f1), 1e-6);
    if (m.floating()) {
      // The base blocks alone: the finite-difference Jacobians' 6 x 6 corners (the rest of
      // them is identity, checked above through the whole Jacobians).
      qd::MatrixX B0(6, 6), B1(6, 6);
      qd::dIntegrateBaseBlocks(v, B0, B1);
      EXPECT_LT(relativeError(B0, fq.topLeftCorner(6, 6)), 1e-6);
      EXPECT_LT(relativeError(B1, fv.topLeftCorner(6, 6)), 1e-6);
      qd::dDifferenceBaseBlock(q, q1, B0, qd::Argument::First);
      qd::dDifferenceBaseBlock(q, q1, B1, qd::Argument::Second);
      EXPECT_LT(relativeError(B0, f0.topLeftCorner(6, 6)), 1e-6);
      EXPECT_LT(relativeError(B1, f1.topLeftCorner(6, 6)), 1e-6);
    }
  }
}

TEST_P(ConfigurationOnRobots, RandomConfigurationRespectsLimitsAndUnitQuaternion) {
  const qd::Model m = model();
  std::mt19937 rng(6);
  for (int trial = 0; trial < 50; ++trial) {
    const qd::VectorX q = qd::randomConfiguration(m, rng);
    if (m.floating()) {
      EXPECT_NEAR(q.segment<4>(3).norm(), 1.0, 1e-12);
    }
    const qd::VectorX joints = q.tail(m.nj());
    EXPECT_TRUE((joints.array() >= m.lower_position_limit.array()).all());
    EXPECT_TRUE((joints.array() <= m.upper_position_limit.array()).all());
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, ConfigurationOnRobots, ::testing::Values("q12", "arm7"));

}  // namespace
