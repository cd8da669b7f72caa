// quadmpc-bench: builds a locomotion problem for a URDF (a trot or walk from LocomotionProblem,
// or the structure of Crocoddyl's quadruped walking benchmark), or a random constrained LQ
// (lq), and times FDDP, Box-FDDP or ProxDDP solves from the same initial guess, printing the
// phase times (median, p90 over the repeats) as JSON.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <vector>

#include "core_exchange.hpp"
#include "options.hpp"
#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/dynamics/urdf.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"
#include "quadmpc/solver/multibody/walking_benchmark.hpp"
#include "quadmpc/solver/solver_box_fddp.hpp"
#include "quadmpc/solver/solver_proxddp.hpp"
#include "random_lq.hpp"

namespace quadmpc::bench {
namespace {

using solver::StanceMask;

// The standing state: every leg in the given posture, the base raised until the lowest foot
// touches z = 0.
Eigen::VectorXd standingState(const dynamics::Model& model, const Options& o) {
  if (!model.floating() || model.nj() != 12) {
    throw std::invalid_argument("the robot must have a floating base and 12 joints");
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nq + model.nv);
  x.head(model.nq) = dynamics::neutral(model);
  for (int j = 0; j < 12; ++j) x[7 + j] = o.leg_posture[j % 3];
  dynamics::Data pin(model);
  dynamics::forwardKinematics(model, pin, x.head(model.nq));
  double lowest = 0.0;
  for (const auto& name : o.feet) {
    lowest =
        std::min(lowest, dynamics::updateFramePlacement(model, pin, model.frameId(name)).p.z());
  }
  x[2] = -lowest;
  return x;
}

// Bits 0 LF, 1 RF, 2 LH, 3 RH.
std::vector<StanceMask> schedule(const Options& o) {
  std::vector<StanceMask> s;
  auto add = [&](StanceMask m, int n) {
    for (int i = 0; i < n; ++i) s.push_back(m);
  };
  add(0b1111, 2);
  if (o.gait == "trot") {
    add(0b1001, o.knots_per_step);
    add(0b1111, 2);
    add(0b0110, o.knots_per_step);
  } else {
    for (int foot : {3, 1, 2, 0}) {  // RH, RF, LH, LF
      add(static_cast<StanceMask>(0b1111 & ~(1 << foot)), o.knots_per_step);
      add(0b1111, 2);
    }
  }
  return s;
}

struct Stat {
  double median, p90;
};

Stat stat(std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  const auto n = ms.size();
  return {ms[n / 2], ms[std::min(n - 1, (n * 9) / 10)]};
}

std::unique_ptr<solver::SolverFDDP> makeSolver(const Options& o,
                                               std::shared_ptr<solver::ShootingProblem> problem) {
  std::unique_ptr<solver::SolverFDDP> solver;
  if (o.method == "box-fddp") {
    solver = std::make_unique<solver::SolverBoxFDDP>(problem);
  } else if (o.method == "proxddp") {
    solver = std::make_unique<solver::SolverProxDDP>(problem);
  } else {
    solver = std::make_unique<solver::SolverFDDP>(problem);
  }
  solver->parallel_riccati = o.parallel_riccati == "on"     ? solver::ParallelRiccati::kOn
                             : o.parallel_riccati == "auto" ? solver::ParallelRiccati::kAuto
                                                            : solver::ParallelRiccati::kOff;
  return solver;
}

// The median and p90 of each sample, as the JSON object's members.
void print(const char* key, const std::vector<double>& v, bool last) {
  const Stat s = stat(v);
  std::printf("  \"%s\": {\"median\": %.4f, \"p90\": %.4f}%s\n", key, s.median, s.p90,
              last ? "" : ",");
}

// One backward and one forward pass of the constrained LQ, from a zero guess (one iteration:
// the gaps, the initial state's included, close in it).
int runLq(const Options& o) {
  auto problem = randomConstrainedLQ(o.nx, o.nu, o.nc, o.knots, o.seed);
  problem->setThreads(o.threads);
  auto solver = makeSolver(o, problem);
  for (int w = 0; w < 3; ++w) solver->solve({}, {}, 1);
  std::vector<double> backward, forward, total;
  for (int r = 0; r < o.repeats; ++r) {
    solver->solve({}, {}, 1);
    const auto& t = solver->timings();
    backward.push_back(1e3 * t.backward);
    forward.push_back(1e3 * t.forward);
    total.push_back(1e3 * (t.backward + t.forward));
  }
  std::printf("{\n  \"mode\": \"lq\",\n  \"method\": \"%s\",\n", o.method.c_str());
  std::printf("  \"nx\": %d,\n  \"nu\": %d,\n  \"nc\": %d,\n  \"knots\": %d,\n", o.nx, o.nu, o.nc,
              o.knots);
  std::printf("  \"threads\": %d,\n  \"parallel_riccati\": \"%s\",\n  \"repeats\": %d,\n",
              o.threads, o.parallel_riccati.c_str(), o.repeats);
  print("backward_ms", backward, false);
  print("forward_ms", forward, false);
  print("total_ms", total, true);
  std::printf("}\n");
  return 0;
}

int run(const Options& o) {
  if (o.mode == "lq") return runLq(o);
  if (o.mode == "exchange") {
    std::printf("{\n  \"mode\": \"exchange\",\n  \"exchange_us\": %.3f\n}\n",
                coreExchangeMicroseconds(std::max(o.repeats, 1000)));
    return 0;
  }
  auto model = std::make_shared<const dynamics::Model>(dynamics::buildModelFromUrdf(o.urdf));
  const Eigen::VectorXd x0 = standingState(*model, o);
  std::shared_ptr<solver::ShootingProblem> problem;
  std::vector<Eigen::VectorXd> xs, us;
  std::unique_ptr<solver::LocomotionProblem> loco;  // keeps the gait problem's knots alive
  if (o.mode == "crocoddyl-walk") {
    solver::WalkingBenchmarkOptions walk;
    walk.feet = o.feet;
    walk.knots_per_step = o.knots_per_step;
    walk.dt = o.dt;
    auto bench = solver::buildWalkingBenchmark(model, x0, walk);
    problem = bench.problem;
    xs = bench.xs;
    us = bench.us;
  } else {
    const auto stance = schedule(o);
    solver::LocomotionSettings settings;
    settings.feet = o.feet;
    settings.knots = static_cast<int>(stance.size());
    settings.dt = o.dt;
    if (o.constrained) {
      settings.mu = 0.3;
      settings.cone_facets = 8;
      settings.min_normal_force = 1.0;
      settings.torque_limits = settings.velocity_limits = settings.swing_clearance = true;
    }
    loco = std::make_unique<solver::LocomotionProblem>(model, x0, settings);
    solver::LocomotionCommand cmd;
    cmd.vx = o.vx;
    cmd.body_height = x0[2];
    loco->update(x0, stance, cmd);
    loco->standingGuess(x0, xs, us);
    problem = loco->problem();
  }
  problem->setThreads(o.threads);
  auto solver = makeSolver(o, problem);
  solver::SolverFDDP& fddp = *solver;
  fddp.use_transition_factors = !o.dense_transitions;
  for (int w = 0; w < 3; ++w) fddp.solve(xs, us, o.iters);  // warm-up (thread pool, caches)

  std::vector<double> iter, calc, calcdiff, backward, forward;
  for (int r = 0; r < o.repeats; ++r) {
    fddp.solve(xs, us, o.iters);
    const auto& t = fddp.timings();
    const double per = 1e3 / std::max(1, fddp.iterations());
    iter.push_back(t.total * per);
    calc.push_back(t.calc * per);
    calcdiff.push_back(t.calc_diff * per);
    backward.push_back(t.backward * per);
    forward.push_back(t.forward * per);
  }
  std::printf("{\n  \"mode\": \"%s\",\n", o.mode == "gait" ? o.gait.c_str() : o.mode.c_str());
  std::printf("  \"method\": \"%s\",\n  \"constrained\": %s,\n", o.method.c_str(),
              o.constrained ? "true" : "false");
  std::printf("  \"knots\": %d,\n  \"nx\": %d,\n  \"ndx\": %d,\n  \"nu\": %d,\n", problem->T() + 1,
              problem->nx(), problem->ndx(), problem->nuMax());
  std::printf("  \"parallel_riccati\": \"%s\",\n", o.parallel_riccati.c_str());
  std::printf("  \"threads\": %d,\n  \"iters\": %d,\n  \"repeats\": %d,\n", o.threads, o.iters,
              o.repeats);
  std::printf("  \"transitions\": \"%s\",\n", o.dense_transitions ? "dense" : "factored");
  print("iter_ms", iter, false);
  print("calc_ms", calc, false);
  print("calcdiff_ms", calcdiff, false);
  print("backward_ms", backward, false);
  print("forward_ms", forward, true);
  std::printf("}\n");
  return 0;
}

}  // namespace
}  // namespace quadmpc::bench

int main(int argc, char** argv) {
  try {
    const auto options = quadmpc::bench::parseOptions(argc, argv);
    if (options.help) {
      std::fputs(quadmpc::bench::usage(), stdout);
      return 0;
    }
    return quadmpc::bench::run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-bench: %s\n%s", e.what(), quadmpc::bench::usage());
    return 2;
  }
}
