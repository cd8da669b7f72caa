// Gait tables and the scheduler: contact patterns against hand-written tables, duty factors,
// transitions (trot → stand without a flight phase, gait → gait at the cycle boundary), the
// horizon preview, allocation-freedom.
#include "quadmpc/daemon/gait_scheduler.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"

namespace quadmpc::daemon {
namespace {

constexpr ContactMask FL = 1, FR = 2, RL = 4, RR = 8;

// Expected stance sets at phases 0.05, 0.30, 0.55, 0.80 of each gait, worked out by hand from
// the definitions in gait.hpp.
struct Pattern {
  GaitType gait;
  ContactMask at[4];
};
const Pattern kPatterns[] = {
    {GaitType::Stand, {FL | FR | RL | RR, FL | FR | RL | RR, FL | FR | RL | RR, FL | FR | RL | RR}},
    {GaitType::Trot, {FL | RR, FL | RR, FR | RL, FR | RL}},
    // walk, duty 0.75: FL stance [0, .75), RR [.25, 1), FR [.5, 1.25), RL [.75, 1.5)
    {GaitType::Walk, {FL | FR | RL, FL | RL | RR, FL | FR | RR, FR | RL | RR}},
    {GaitType::Pace, {FL | RL, FL | RL, FR | RR, FR | RR}},
    {GaitType::Bound, {FL | FR, FL | FR, RL | RR, RL | RR}},
    {GaitType::Pronk, {FL | FR | RL | RR, FL | FR | RL | RR, 0, 0}},
};

TEST(DaemonGait, TablesGiveTheExpectedContactPatterns) {
  const double phases[4] = {0.05, 0.30, 0.55, 0.80};
  for (const Pattern& p : kPatterns) {
    const Gait g = defaultGait(p.gait);
    for (int i = 0; i < 4; ++i)
      EXPECT_EQ(g.contacts(phases[i]), p.at[i]) << toString(p.gait) << " at " << phases[i];
  }
}

TEST(DaemonGait, DutyFactorIsEachFootsStanceFraction) {
  for (int t = 0; t < kNumGaitTypes; ++t) {
    const Gait g = defaultGait(static_cast<GaitType>(t));
    constexpr int kSamples = 10000;
    for (int f = 0; f < kNumFeet; ++f) {
      int stance = 0;
      for (int i = 0; i < kSamples; ++i) stance += g.footInStance((i + 0.5) / kSamples, f);
      EXPECT_NEAR(static_cast<double>(stance) / kSamples, g.duty, 1e-4)
          << toString(g.type) << " foot " << f;
    }
  }
  EXPECT_DOUBLE_EQ(defaultGait(GaitType::Walk).duty, 0.75);
  EXPECT_DOUBLE_EQ(defaultGait(GaitType::Trot).stanceDuration(), 0.25);
  EXPECT_DOUBLE_EQ(defaultGait(GaitType::Walk).swingDuration(), 0.25);
}

TEST(DaemonGait, NamesRoundTrip) {
  for (int t = 0; t < kNumGaitTypes; ++t) {
    const auto type = static_cast<GaitType>(t);
    EXPECT_EQ(gaitFromString(toString(type)), type);
  }
  EXPECT_FALSE(gaitFromString("gallop").has_value());
}

TEST(DaemonGaitScheduler, StandToTrotStartsAtOnceAndAdvancesThePhase) {
  GaitScheduler s;
  EXPECT_EQ(s.contacts(), kAllFeet);
  s.advance(0.3);
  EXPECT_EQ(s.contacts(), kAllFeet);
  s.request(GaitType::Trot);
  EXPECT_EQ(s.gait(), GaitType::Trot);
  EXPECT_EQ(s.contacts(), FL | RR);
  s.advance(0.3);  // 0.3 s of a 0.5 s cycle
  EXPECT_NEAR(s.phase(), 0.6, 1e-12);
  EXPECT_EQ(s.contacts(), FR | RL);
  // FL swings over phases [0.5, 1): at 0.6 it is 20 % through its swing.
  EXPECT_NEAR(s.swingProgress(kFL), 0.2, 1e-12);
  EXPECT_EQ(s.swingProgress(kFR), -1.0);
}

// From every phase of a trot, asking for stand never leaves fewer feet on the ground than
// before, never leaves none, and reaches four feet within one swing duration.
TEST(DaemonGaitScheduler, TrotToStandHasNoFlightPhase) {
  constexpr double dt = 0.001;
  for (int start = 0; start < 500; start += 7) {
    GaitScheduler s;
    s.request(GaitType::Trot);
    for (int i = 0; i < start; ++i) s.advance(dt);
    s.request(GaitType::Stand);
    int previous = contactCount(s.contacts());
    EXPECT_GE(previous, 2);
    int ticks = 0;
    while (s.gait() != GaitType::Stand && ticks < 1000) {
      s.advance(dt);
      ++ticks;
      const int now = contactCount(s.contacts());
      ASSERT_GE(now, previous) << "a foot lifted while settling, start tick " << start;
      ASSERT_GT(now, 0);
      previous = now;
    }
    EXPECT_EQ(s.gait(), GaitType::Stand);
    EXPECT_LE(ticks * dt, defaultGait(GaitType::Trot).swingDuration() + 2 * dt) << start;
    EXPECT_EQ(s.contacts(), kAllFeet);
  }
}

TEST(DaemonGaitScheduler, GaitToGaitSwitchesAtTheCycleBoundary) {
  GaitScheduler s;
  s.request(GaitType::Trot);
  s.advance(0.1);  // phase 0.2
  s.request(GaitType::Walk);
  EXPECT_TRUE(s.transitioning());
  s.advance(0.39);  // phase 0.98: still trot
  EXPECT_EQ(s.gait(), GaitType::Trot);
  EXPECT_EQ(s.contacts(), FR | RL);
  s.advance(0.02);  // crosses the boundary by 0.01 s: walk at 0.01 s / 1.0 s
  EXPECT_EQ(s.gait(), GaitType::Walk);
  EXPECT_NEAR(s.phase(), 0.01, 1e-9);
  EXPECT_EQ(s.contacts(), FL | FR | RL);
  EXPECT_FALSE(s.transitioning());
}

TEST(DaemonGaitScheduler, RetimingTheRunningGaitWaitsForTheCycleBoundary) {
  GaitScheduler s;  // trot 0.5 s, duty 0.5
  s.request(GaitType::Trot);
  s.advance(0.1);  // phase 0.2
  ASSERT_TRUE(s.retime(GaitType::Trot, 0.8, 0.6));
  EXPECT_TRUE(s.retimePending());
  EXPECT_EQ(s.gaitTable(GaitType::Trot).period_s, 0.5);  // not mid-step
  s.advance(0.39);                                       // phase 0.98 of the old timing
  EXPECT_NEAR(s.phase(), 0.98, 1e-9);
  EXPECT_EQ(s.contacts(), FR | RL);
  s.advance(0.02);  // crosses the boundary by 0.01 s: 0.01 / 0.8 into the new cycle
  EXPECT_FALSE(s.retimePending());
  EXPECT_EQ(s.gaitTable(GaitType::Trot).period_s, 0.8);
  EXPECT_EQ(s.gaitTable(GaitType::Trot).duty, 0.6);
  EXPECT_NEAR(s.phase(), 0.0125, 1e-9);
  // Duty 0.6: FR and RL (offset 0.5, foot phase 0.5125) are still in stance with FL and RR.
  EXPECT_EQ(s.contacts(), kAllFeet);
  s.advance(0.8 * 0.6);  // FL and RR lift off after 0.6 of the new 0.8 s cycle
  EXPECT_EQ(s.contacts(), FR | RL);
}

TEST(DaemonGaitScheduler, RetimingAnotherGaitAppliesAtOnceAndBadTimingsAreRefused) {
  GaitScheduler s;
  s.request(GaitType::Trot);
  s.advance(0.1);
  ASSERT_TRUE(s.retime(GaitType::Pace, 0.4, 0.55));
  EXPECT_FALSE(s.retimePending());
  EXPECT_EQ(s.gaitTable(GaitType::Pace).period_s, 0.4);
  EXPECT_FALSE(s.retime(GaitType::Stand, 0.4, 0.5));
  EXPECT_FALSE(s.retime(GaitType::Trot, 0.0, 0.5));
  EXPECT_FALSE(s.retime(GaitType::Trot, 0.5, 1.5));
  EXPECT_FALSE(s.retime(GaitType::Trot, 0.5, std::nan("")));
  EXPECT_EQ(s.gaitTable(GaitType::Trot).period_s, 0.5);
  // Asking for the running gait's own timing cancels a pending retime.
  ASSERT_TRUE(s.retime(GaitType::Trot, 0.7, 0.5));
  ASSERT_TRUE(s.retime(GaitType::Trot, 0.5, 0.5));
  EXPECT_FALSE(s.retimePending());
  // Settling to stand: the new timing is in the table once the gait has stopped.
  ASSERT_TRUE(s.retime(GaitType::Trot, 0.7, 0.5));
  s.request(GaitType::Stand);
  for (int i = 0; i < 100 && s.gait() != GaitType::Stand; ++i) s.advance(0.01);
  ASSERT_EQ(s.gait(), GaitType::Stand);
  EXPECT_EQ(s.gaitTable(GaitType::Trot).period_s, 0.7);
}

// Between the gaits without a flight phase of their own (stand, trot, walk, pace, bound), every
// switch, requested at any phase, keeps at least one foot down throughout, and it happens at
// the old gait's cycle boundary (with one foot, FL, touching down).
TEST(DaemonGaitScheduler, GaitToGaitSwitchesNeverCreateAFlightPhase) {
  const GaitType grounded[] = {GaitType::Stand, GaitType::Trot, GaitType::Walk, GaitType::Pace,
                               GaitType::Bound};
  constexpr double dt = 0.001;
  for (GaitType from : grounded) {
    for (GaitType to : grounded) {
      if (from == to) continue;
      for (int start = 0; start < 1000; start += 37) {
        SCOPED_TRACE(std::string(toString(from)) + " -> " + toString(to) + " at tick " +
                     std::to_string(start));
        GaitScheduler s;
        s.request(from);
        for (int i = 0; i < start; ++i) s.advance(dt);
        s.request(to);
        int ticks = 0;
        while (s.gait() != to && ticks < 3000) {
          ASSERT_GT(contactCount(s.contacts()), 0);
          const double before = s.phase();
          s.advance(dt);
          ++ticks;
          if (s.gait() == to && from != GaitType::Stand && to != GaitType::Stand) {
            EXPECT_GT(before, 0.9);      // the old cycle was ending
            EXPECT_LT(s.phase(), 0.05);  // the new one starts
            EXPECT_TRUE(inContact(s.contacts(), kFL));
          }
        }
        ASSERT_EQ(s.gait(), to);
        for (int i = 0; i < 1000; ++i) {
          s.advance(dt);
          ASSERT_GT(contactCount(s.contacts()), 0);
        }
      }
    }
  }
}

TEST(DaemonGaitScheduler, RequestingTheCurrentGaitCancelsAPendingSwitch) {
  GaitScheduler s;
  s.request(GaitType::Trot);
  s.request(GaitType::Pace);
  s.request(GaitType::Trot);
  s.advance(0.6);
  EXPECT_EQ(s.gait(), GaitType::Trot);
  EXPECT_NEAR(s.phase(), 0.2, 1e-12);
}

TEST(DaemonGaitScheduler, HorizonScheduleMatchesSteppingAndShowsTheTransition) {
  GaitScheduler s;
  s.request(GaitType::Trot);
  s.advance(0.2);
  s.request(GaitType::Stand);
  constexpr int kN = 60;
  constexpr double dt = 0.01;
  ContactMask schedule[kN];
  s.contactSchedule(dt, kN, schedule);
  GaitScheduler stepped = s;
  for (int i = 0; i < kN; ++i) {
    EXPECT_EQ(schedule[i], stepped.contacts()) << i;
    stepped.advance(dt);
  }
  EXPECT_EQ(schedule[0], FL | RR);  // phase 0.4: FL RR in stance, FR RL swinging
  EXPECT_EQ(schedule[kN - 1], kAllFeet);
  // The preview did not change the scheduler itself.
  EXPECT_EQ(s.gait(), GaitType::Trot);
  EXPECT_NEAR(s.phase(), 0.4, 1e-12);
}

TEST(DaemonGaitScheduler, PronkHasItsFlightPhase) {
  GaitScheduler s;
  s.request(GaitType::Pronk);
  s.advance(0.3);
  EXPECT_EQ(s.contacts(), 0);  // by design
}

TEST(DaemonGaitScheduler, RejectsBadTables) {
  std::array<Gait, kNumGaitTypes> table;
  for (int i = 0; i < kNumGaitTypes; ++i) table[i] = defaultGait(static_cast<GaitType>(i));
  auto broken = table;
  broken[1].duty = 0.0;
  EXPECT_THROW(GaitScheduler{broken}, std::invalid_argument);
  broken = table;
  broken[2].period_s = -1.0;
  EXPECT_THROW(GaitScheduler{broken}, std::invalid_argument);
  broken = table;
  broken[3].offset[2] = 1.0;
  EXPECT_THROW(GaitScheduler{broken}, std::invalid_argument);
  broken = table;
  broken[0].duty = 0.9;
  EXPECT_THROW(GaitScheduler{broken}, std::invalid_argument);
  EXPECT_NO_THROW(GaitScheduler{table});
}

TEST(DaemonGaitScheduler, AdvanceAndScheduleDoNotAllocate) {
  GaitScheduler s;
  ContactMask schedule[100];
  test::AllocationScope scope;
  s.request(GaitType::Trot);
  for (int i = 0; i < 2000; ++i) {
    s.advance(0.001);
    if (i == 700) s.request(GaitType::Walk);
    if (i == 1500) s.request(GaitType::Stand);
    if (i % 100 == 0) s.contactSchedule(0.005, 100, schedule);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(s.gait(), GaitType::Stand);
}

}  // namespace
}  // namespace quadmpc::daemon
