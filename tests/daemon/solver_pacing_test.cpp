// SolverPacing, the solver thread's clock: absolute deadlines a period apart, no catching up
// after an overrun, and the rest after each solve that keeps the solver under its duty cycle
// (and so inside the core's real-time budget, which the control thread shares).
#include <gtest/gtest.h>

#include "quadmpc/daemon/solver_thread.hpp"

namespace quadmpc::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(DaemonSolverPacing, QuickSolvesRunOnAbsoluteDeadlines) {
  SolverPacing pacing(100.0, 0.8, 0);
  bool rested = true;
  EXPECT_EQ(pacing.next(0, rested), 10 * kMs);
  EXPECT_FALSE(rested);
  pacing.solved(10 * kMs, 14 * kMs);  // 4 ms of a 10 ms period: 40 %
  // Woken a little late, the next deadline still counts from the last one.
  EXPECT_EQ(pacing.next(14 * kMs, rested), 20 * kMs);
  EXPECT_FALSE(rested);
}

TEST(DaemonSolverPacing, AnOverrunStartsAtOnceWithoutCatchingUp) {
  SolverPacing pacing(100.0, 1.0, 0);  // no duty-cycle limit
  bool rested = true;
  pacing.next(0, rested);
  pacing.solved(10 * kMs, 35 * kMs);  // 25 ms: two deadlines missed
  EXPECT_EQ(pacing.next(35 * kMs, rested), 35 * kMs);
  EXPECT_FALSE(rested);
  pacing.solved(35 * kMs, 38 * kMs);
  EXPECT_EQ(pacing.next(38 * kMs, rested), 45 * kMs);  // back on a period from the restart
}

TEST(DaemonSolverPacing, SlowSolvesRestToStayUnderTheDutyCycle) {
  SolverPacing pacing(100.0, 0.8, 0);
  bool rested = false;
  pacing.next(0, rested);
  pacing.solved(10 * kMs, 22 * kMs);  // 12 ms, longer than the period
  // At 80 %: rest 12 · 0.2 / 0.8 = 3 ms, so the next solve starts at 25 ms, not at once.
  EXPECT_EQ(pacing.next(22 * kMs, rested), 25 * kMs);
  EXPECT_TRUE(rested);
  // Solve after solve at 12 ms each, the share of the core stays at 80 %.
  std::int64_t t = 25 * kMs, busy = 0;
  const std::int64_t begin = t;
  for (int i = 0; i < 100; ++i) {
    pacing.solved(t, t + 12 * kMs);
    busy += 12 * kMs;
    t = pacing.next(t + 12 * kMs, rested);
  }
  EXPECT_NEAR(static_cast<double>(busy) / static_cast<double>(t - begin), 0.8, 1e-9);
}

}  // namespace
}  // namespace quadmpc::daemon
