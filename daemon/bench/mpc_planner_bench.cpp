// One solver-thread cycle (MpcPlanner::plan: schedule, knot update, warm-start shift, the
// configured FDDP iterations, policy write-out) with the shipped config, standing and trotting.
// The solver rate the daemon can reach on one core is 1 / this time.
//   quadmpc_daemon_planner_bench [--config FILE] [google-benchmark flags]
#include <cstring>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "quadmpc/daemon/mpc_planner.hpp"

namespace {

using namespace quadmpc::daemon;

std::string g_config = QUADMPC_DEFAULT_CONFIG;

void run(benchmark::State& state, bool trot) {
  const DaemonConfig config = loadDaemonConfig(g_config);
  const auto model = std::make_shared<const quadmpc::dynamics::Model>(buildRobotModel(config));
  MpcPlanner planner(model, config);
  auto policy = std::make_unique<Policy>();
  const Eigen::VectorXd x = standingState(config, *model);
  EstimateSnapshot estimate;
  estimate.t_ns = 1'000'000'000;
  estimate.q = x.head(kNq);
  estimate.v = x.tail(kNv);
  estimate.safety_state =
      static_cast<std::uint8_t>(trot ? SafetyState::Locomote : SafetyState::Stand);
  quadmpc::dds::CommandSnapshot command;
  command.gait.mode = trot ? quadmpc::dds::Mode::kLocomote : quadmpc::dds::Mode::kStand;
  command.gait.gait = quadmpc::dds::Gait::kTrot;
  command.gait.body_height = config.gaits.body_height;
  command.gait.step_height = config.gaits.step_height;
  command.velocity.vx = trot ? 0.5 : 0.0;
  command.has_velocity = true;
  command.velocity_timeout_s = 1e9;
  // Warm up into the gait (the velocity ramp), so the timed plans are steady-state ones.
  for (int i = 0; i < 100; ++i) {
    estimate.t_ns += 10'000'000;
    planner.plan(estimate, command, *policy);
  }
  for (auto _ : state) {
    estimate.t_ns += 10'000'000;
    ++estimate.tick;
    benchmark::DoNotOptimize(planner.plan(estimate, command, *policy));
  }
  state.counters["knots"] = config.solver.knots;
  state.counters["iterations"] = config.solver.iterations;
  state.counters["rate_hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_MpcPlanStand(benchmark::State& state) {
  run(state, false);
}
void BM_MpcPlanTrot(benchmark::State& state) {
  run(state, true);
}
BENCHMARK(BM_MpcPlanStand)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MpcPlanTrot)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--config") == 0) {
      g_config = argv[i + 1];
      for (int j = i; j + 2 < argc + 1; ++j) argv[j] = argv[j + 2];
      argc -= 2;
      break;
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
