// A NaN or Inf given to the dynamics (a diverging solver trajectory, say) must not outlive the
// call: the branch-sparse passes rely on Data's untouched entries staying zero, and a non-finite
// number spread into them would make every later result NaN. After one bad call, a call with
// good arguments must give exactly what a fresh Data gives.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "alloc_counter.hpp"
#include "robots.hpp"

namespace qd = quadmpc::dynamics;

namespace {

struct Arguments {
  qd::VectorX q, v, tau;
};

// One guarded entry point, and the results it is compared on.
struct Algorithm {
  std::string name;
  std::function<void(const qd::Model&, qd::Data&, const Arguments&)> run;
};

qd::ContactSet feet(const qd::Model& model) {
  qd::ContactSet set;
  for (const char* foot : {"FL_foot", "FR_foot", "RL_foot", "RR_foot"}) {
    set.add(model.frameId(foot));
  }
  set.kd = 50.0;
  return set;
}

std::vector<Algorithm> algorithms(const qd::ContactSet& contacts) {
  return {
      {"rnea derivatives",
       [](const qd::Model& m, qd::Data& d, const Arguments& x) {
         qd::computeRNEADerivatives(m, d, x.q, x.v, x.tau);
       }},
      {"aba derivatives",
       [](const qd::Model& m, qd::Data& d, const Arguments& x) {
         qd::computeABADerivatives(m, d, x.q, x.v, x.tau);
       }},
      {"contact dynamics",
       [contacts](const qd::Model& m, qd::Data& d, const Arguments& x) {
         qd::contactDynamics(m, d, x.q, x.v, x.tau, contacts);
       }},
      {"contact derivatives",
       [contacts](const qd::Model& m, qd::Data& d, const Arguments& x) {
         qd::computeContactDynamicsDerivatives(m, d, x.q, x.v, x.tau, contacts, 6);
       }},
      {"impulse derivatives",
       [contacts](const qd::Model& m, qd::Data& d, const Arguments& x) {
         qd::computeImpulseDynamicsDerivatives(m, d, x.q, x.v, contacts);
       }},
  };
}

// Everything the algorithms above return, as one matrix per quantity.
std::vector<qd::MatrixX> results(const qd::Data& d) {
  return {d.tau,
          d.ddq,
          qd::MatrixX(d.dtau_dx),
          qd::MatrixX(d.ddq_dx),
          qd::MatrixX(d.ddq_dtau.rightCols(12)),
          qd::MatrixX(d.dlambda_dx.topRows(12)),
          d.lambda};
}

TEST(DynamicsNonFinite, OneBadCallLeavesNothingBehind) {
  const qd::Model model = quadmpc::test::loadQ12();
  const qd::ContactSet contacts = feet(model);
  std::mt19937 rng(8);
  const Arguments good{qd::randomConfiguration(model, rng),
                       quadmpc::test::randomVector(model.nv, rng),
                       quadmpc::test::randomVector(model.nv, rng, 10.0)};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  int cases = 0;
  for (const Algorithm& algorithm : algorithms(contacts)) {
    qd::Data fresh(model);
    algorithm.run(model, fresh, good);
    const auto expected = results(fresh);
    for (double bad : {nan, inf}) {
      for (int which = 0; which < 3; ++which) {
        Arguments broken = good;
        (which == 0 ? broken.q : which == 1 ? broken.v : broken.tau)[8] = bad;
        qd::Data data(model);
        algorithm.run(model, data, good);
        algorithm.run(model, data, broken);
        EXPECT_TRUE(data.tainted || which == 2) << algorithm.name;  // impulses ignore τ
        algorithm.run(model, data, good);
        EXPECT_FALSE(data.tainted) << algorithm.name;
        const auto got = results(data);
        for (std::size_t r = 0; r < got.size(); ++r) {
          EXPECT_TRUE(got[r] == expected[r])
              << algorithm.name << ", " << bad << " in argument " << which << ", result " << r;
        }
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 30);
}

TEST(DynamicsNonFinite, RestoringTheZerosDoesNotAllocate) {
  const qd::Model model = quadmpc::test::loadQ12();
  const qd::ContactSet contacts = feet(model);
  qd::Data data(model);
  std::mt19937 rng(9);
  qd::VectorX q = qd::randomConfiguration(model, rng);
  const qd::VectorX v = quadmpc::test::randomVector(model.nv, rng);
  const qd::VectorX tau = quadmpc::test::randomVector(model.nv, rng);
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, contacts, 6);
  const qd::MatrixX expected(data.ddq_dx);
  quadmpc::test::AllocationScope scope;
  const double q8 = q[8];
  q[8] = std::numeric_limits<double>::quiet_NaN();
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, contacts, 6);
  q[8] = q8;
  qd::computeContactDynamicsDerivatives(model, data, q, v, tau, contacts, 6);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(qd::MatrixX(data.ddq_dx) == expected);
}

}  // namespace
