// The parallel backward pass (ParallelRiccati::kOn) against the serial one on the same problem:
// every gain K_k, k_k, the value function and the iterates agree to 1e-9 relative, for FDDP,
// Box-FDDP (whose gains come from a box QP) and ProxDDP (constraint rows in the cost), on random
// LQs of a quadruped's size (dense Jacobians: Eigen's blocked products round differently on a
// thread's share of the columns, about 1e-15) and bit for bit on the walking problem's factored
// Jacobians.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "constrained_lq.hpp"
#include "multibody_test_support.hpp"
#include "quadmpc/solver/solver_box_fddp.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"
#include "solver_test_models.hpp"

namespace quadmpc::solver::test {
namespace {

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).lpNorm<Eigen::Infinity>() / std::max(1.0, b.lpNorm<Eigen::Infinity>());
}

// The largest relative difference between two solvers' policies and value functions.
struct Difference {
  double K = 0.0, k = 0.0, Vxx = 0.0, Vx = 0.0, xs = 0.0, us = 0.0;
};

Difference compare(const SolverDDP& a, const SolverDDP& b) {
  Difference d;
  for (std::size_t t = 0; t < a.K().size(); ++t) {
    d.K = std::max(d.K, relative(b.K()[t], a.K()[t]));
    d.k = std::max(d.k, relative(b.k()[t], a.k()[t]));
    d.us = std::max(d.us, relative(b.us()[t], a.us()[t]));
  }
  for (std::size_t t = 0; t < a.Vxx().size(); ++t) {
    d.Vxx = std::max(d.Vxx, relative(b.Vxx()[t], a.Vxx()[t]));
    d.Vx = std::max(d.Vx, relative(b.Vx()[t], a.Vx()[t]));
    d.xs = std::max(d.xs, relative(b.xs()[t], a.xs()[t]));
  }
  return d;
}

void expectClose(const Difference& d, double tolerance, const std::string& what) {
  EXPECT_LT(d.K, tolerance) << what << ": K";
  EXPECT_LT(d.k, tolerance) << what << ": k";
  EXPECT_LT(d.Vxx, tolerance) << what << ": Vxx";
  EXPECT_LT(d.Vx, tolerance) << what << ": Vx";
  EXPECT_LT(d.xs, tolerance) << what << ": xs";
  EXPECT_LT(d.us, tolerance) << what << ": us";
}

// One Newton step of an LQ (one backward and one forward pass): the whole solution.
template <typename Solver>
void checkOneStep(const std::shared_ptr<ShootingProblem>& problem, int threads,
                  const std::string& what) {
  problem->setThreads(threads);
  Solver serial(problem);
  Solver parallel(problem);
  serial.parallel_riccati = ParallelRiccati::kOff;
  parallel.parallel_riccati = ParallelRiccati::kOn;
  serial.solve({}, {}, 1);
  parallel.solve({}, {}, 1);
  ASSERT_TRUE(serial.gainsValid()) << what;
  ASSERT_TRUE(parallel.gainsValid()) << what;
  EXPECT_EQ(serial.iterations(), parallel.iterations()) << what;
  EXPECT_NEAR(serial.cost(), parallel.cost(), 1e-9 * std::max(1.0, std::abs(serial.cost())))
      << what;
  expectClose(compare(serial, parallel), 1e-9, what);
}

TEST(ParallelRiccati, RandomLQsOfAQuadrupedsSizeMatchTheSerialPass) {
  // nx = 36, nu = 12; horizons from a single knot up; teams of 1 to 8 threads (more threads than
  // this 2-core machine has are correctness checks only).
  std::mt19937 rng(17);
  for (const int T : {1, 2, 7, 50, 108}) {
    for (const int threads : {1, 2, 3, 4, 8}) {
      checkOneStep<SolverFDDP>(randomLQProblem(rng, 36, 12, T), threads,
                               "N " + std::to_string(T) + ", P " + std::to_string(threads));
    }
  }
}

TEST(ParallelRiccati, LongHorizonsMatchTheSerialPass) {
  std::mt19937 rng(3);
  for (const int T : {200, 1024}) {
    checkOneStep<SolverFDDP>(randomLQProblem(rng, 36, 12, T), 2, "N " + std::to_string(T));
  }
}

TEST(ParallelRiccati, MoreThreadsThanColumnsLeaveSomeWithNothingToDo) {
  // ndx = 3: a team of 8 has threads whose column ranges are empty.
  std::mt19937 rng(5);
  checkOneStep<SolverFDDP>(randomLQProblem(rng, 3, 2, 20), 8, "nx 3, P 8");
  checkOneStep<SolverFDDP>(randomLQProblem(rng, 5, 1, 20), 4, "nx 5, nu 1, P 4");
}

// A random LQ (nx = 36, nu = 12) whose running knots `modify` changes, on two threads.
template <typename Modify>
std::shared_ptr<ShootingProblem> modifiedLQProblem(std::mt19937& rng, int T, Modify modify) {
  std::vector<ShootingProblem::ModelPtr> running;
  for (int t = 0; t < T; ++t) {
    LinearQuadraticTerms terms = randomLQ(rng, 36, 12);
    modify(t, terms);
    running.push_back(std::make_shared<ActionModelLQ>(terms));
  }
  auto problem = std::make_shared<ShootingProblem>(
      randomVector(rng, 36), running, std::make_shared<ActionModelLQ>(randomLQ(rng, 36, 12, true)));
  problem->setThreads(2);
  return problem;
}

TEST(ParallelRiccati, IllConditionedAndRegularizedProblemsMatch) {
  std::mt19937 rng(11);
  auto problem = modifiedLQProblem(rng, 60, [](int, LinearQuadraticTerms& terms) {
    // Control weights spanning eight orders of magnitude, a near-singular state weight.
    for (int a = 0; a < 12; ++a) terms.R(a, a) += std::pow(10.0, a % 8 - 4);
    terms.R = 0.5 * (terms.R + terms.R.transpose()).eval();
    terms.Q *= 1e-6;
    terms.N *= 1e-3;
    terms.Q.diagonal().array() += 1e-9;
  });
  SolverFDDP serial(problem), parallel(problem);
  parallel.parallel_riccati = ParallelRiccati::kOn;
  // A large regularization on Quu and Vxx, as after failed factorizations.
  serial.solve({}, {}, 1, false, 1e3);
  parallel.solve({}, {}, 1, false, 1e3);
  ASSERT_TRUE(parallel.gainsValid());
  expectClose(compare(serial, parallel), 1e-9, "ill-conditioned, reg 1e3");
}

TEST(ParallelRiccati, AFailedFactorizationFailsOnEveryThreadAlike) {
  // A knot whose Quu is indefinite: both passes refuse it, then regularize until it factors,
  // and agree on the outcome.
  std::mt19937 rng(23);
  auto problem = modifiedLQProblem(rng, 30, [](int t, LinearQuadraticTerms& terms) {
    if (t == 17) terms.R -= 40.0 * Eigen::MatrixXd::Identity(12, 12);
  });
  SolverFDDP serial(problem), parallel(problem);
  parallel.parallel_riccati = ParallelRiccati::kOn;
  serial.solve({}, {}, 3);
  parallel.solve({}, {}, 3);
  EXPECT_EQ(serial.gainsValid(), parallel.gainsValid());
  EXPECT_EQ(serial.iterations(), parallel.iterations());
  EXPECT_DOUBLE_EQ(serial.uReg(), parallel.uReg());
  std::printf("after the indefinite knot: regularization %g, gains valid %d\n", serial.uReg(),
              static_cast<int>(serial.gainsValid()));
  EXPECT_GT(serial.uReg(), 1e-9) << "the indefinite Quu never failed a factorization";
  if (serial.gainsValid()) {
    expectClose(compare(serial, parallel), 1e-9, "after regularization");
  }
}

TEST(ParallelRiccati, BoxFddpGainsComeFromTheSameBoxQp) {
  // A random LQ with control bounds tighter than its free solution: clamped and free controls
  // along the horizon, so the feedback comes from the box QP's free set.
  for (const int threads : {2, 3}) {
    std::mt19937 rng(31);
    std::vector<ShootingProblem::ModelPtr> running;
    for (int t = 0; t < 40; ++t) {
      auto model = std::make_shared<ActionModelLQ>(randomLQ(rng, 36, 12));
      model->setControlBounds(Eigen::VectorXd::Constant(12, -0.3),
                              Eigen::VectorXd::Constant(12, 0.3));
      running.push_back(model);
    }
    auto problem = std::make_shared<ShootingProblem>(
        randomVector(rng, 36), running,
        std::make_shared<ActionModelLQ>(randomLQ(rng, 36, 12, true)));
    problem->setThreads(threads);
    SolverBoxFDDP serial(problem), parallel(problem);
    parallel.parallel_riccati = ParallelRiccati::kOn;
    serial.solve({}, {}, 10);
    parallel.solve({}, {}, 10);
    EXPECT_EQ(serial.iterations(), parallel.iterations());
    expectClose(compare(serial, parallel), 1e-9, "box LQ, P " + std::to_string(threads));
    int clamped = 0, free = 0;
    for (const auto& u : parallel.us()) {
      for (int a = 0; a < 12; ++a) (std::abs(u[a]) > 0.3 - 1e-9 ? clamped : free) += 1;
    }
    EXPECT_GT(clamped, 20) << "too few controls at their bounds: the box QP was not exercised";
    EXPECT_GT(free, 20);
  }
}

TEST(ParallelRiccati, ProxDdpWithInequalityRowsMatches) {
  std::mt19937 rng(29);
  for (const int nc : {0, 32}) {
    const ConstrainedLQ p =
        makeConstrainedLQ(rng, 36, 12, 50, nc, 0, ConstraintSet::Kind::kNegativeOrthant);
    p.problem->setThreads(2);
    SolverProxDDP serial(p.problem), parallel(p.problem);
    parallel.parallel_riccati = ParallelRiccati::kOn;
    serial.solve({}, {}, 20);
    parallel.solve({}, {}, 20);
    EXPECT_EQ(serial.iterations(), parallel.iterations()) << "nc " << nc;
    expectClose(compare(serial, parallel), 1e-9, "proxddp nc " + std::to_string(nc));
    Eigen::VectorXd ya, yb;
    for (int t = 0; t < p.problem->T(); ++t) {
      serial.multipliers(t, ya);
      parallel.multipliers(t, yb);
      if (ya.size() > 0) {
        EXPECT_LT(relative(yb, ya), 1e-9) << "multipliers at knot " << t;
      }
    }
  }
}

TEST(ParallelRiccati, TwentyWalkingIterationsGiveTheSameIterates) {
  // q12's walking problem: structured transition factors, impulse knots (nu = 0), gaps.
  for (const bool box : {false, true}) {
    WalkingBenchmark a = q12Walk();
    WalkingBenchmark b = q12Walk();
    a.problem->setThreads(2);
    b.problem->setThreads(2);
    std::unique_ptr<SolverFDDP> serial, parallel;
    if (box) {
      serial = std::make_unique<SolverBoxFDDP>(a.problem);
      parallel = std::make_unique<SolverBoxFDDP>(b.problem);
    } else {
      serial = std::make_unique<SolverFDDP>(a.problem);
      parallel = std::make_unique<SolverFDDP>(b.problem);
    }
    parallel->parallel_riccati = ParallelRiccati::kOn;
    for (int iteration = 0; iteration < 20; ++iteration) {
      serial->solve(iteration == 0 ? a.xs : serial->xs(), iteration == 0 ? a.us : serial->us(), 1,
                    serial->isFeasible(), iteration == 0 ? SolverDDP::kNoReg : serial->xReg());
      parallel->solve(iteration == 0 ? b.xs : parallel->xs(),
                      iteration == 0 ? b.us : parallel->us(), 1, parallel->isFeasible(),
                      iteration == 0 ? SolverDDP::kNoReg : parallel->xReg());
      const std::string what =
          std::string(box ? "box-fddp" : "fddp") + " iteration " + std::to_string(iteration);
      ASSERT_DOUBLE_EQ(serial->stepLength(), parallel->stepLength()) << what;
      ASSERT_EQ(serial->isFeasible(), parallel->isFeasible()) << what;
      // Bit for bit: on the factored Jacobians every column is formed by the serial pass's own
      // kernels, in the same order, whichever thread forms it.
      const Difference d = compare(*serial, *parallel);
      EXPECT_EQ(d.K, 0.0) << what;
      EXPECT_EQ(d.k, 0.0) << what;
      EXPECT_EQ(d.Vxx, 0.0) << what;
      EXPECT_EQ(d.Vx, 0.0) << what;
      EXPECT_EQ(d.xs, 0.0) << what;
      EXPECT_EQ(d.us, 0.0) << what;
      if (HasFailure()) return;
    }
  }
}

TEST(ParallelRiccati, AutoTimesBothPassesThenKeepsTheFaster) {
  std::mt19937 rng(37);
  auto problem = randomLQProblem(rng, 36, 12, 60);
  problem->setThreads(2);
  SolverFDDP serial(problem), automatic(problem);
  automatic.parallel_riccati = ParallelRiccati::kAuto;
  EXPECT_EQ(automatic.parallelRiccatiChoice(), ParallelRiccati::kAuto);  // measuring
  for (int pass = 0; pass < 16; ++pass) {
    serial.solve({}, {}, 1);
    automatic.solve({}, {}, 1);
    // Either pass gives the serial result while it measures.
    expectClose(compare(serial, automatic), 1e-9, "pass " + std::to_string(pass));
  }
  const ParallelRiccati choice = automatic.parallelRiccatiChoice();
  ASSERT_NE(choice, ParallelRiccati::kAuto) << "still measuring after 16 passes";
  const double s = automatic.serialBackwardMedian(), p = automatic.parallelBackwardMedian();
  EXPECT_GT(s, 0.0);
  EXPECT_GT(p, 0.0);
  EXPECT_EQ(choice == ParallelRiccati::kOn, p < 0.95 * s) << "serial " << s << " s, parallel " << p;
  EXPECT_EQ(automatic.parallelBackwardActive(), choice == ParallelRiccati::kOn);
  std::printf("auto: backward median %.3f ms serial, %.3f ms on 2 threads: %s\n", 1e3 * s, 1e3 * p,
              choice == ParallelRiccati::kOn ? "on" : "off");

  // One thread, or a state too small to split: off without measuring.
  problem->setThreads(1);
  EXPECT_EQ(automatic.parallelRiccatiChoice(), ParallelRiccati::kOff);
  auto small = randomLQProblem(rng, 6, 2, 20);
  small->setThreads(2);
  SolverFDDP tiny(small);
  tiny.parallel_riccati = ParallelRiccati::kAuto;
  EXPECT_EQ(tiny.parallelRiccatiChoice(), ParallelRiccati::kOff);
  EXPECT_FALSE(tiny.parallelBackwardActive());
}

}  // namespace
}  // namespace quadmpc::solver::test
