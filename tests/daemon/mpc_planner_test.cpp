// MpcPlanner, the solver thread's cycle, on the shipped q12 config without a simulator: the
// policy it writes, the gait schedule it follows, the warm start, allocation-free re-planning,
// and what it does with a broken estimate.
#include "quadmpc/daemon/mpc_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include "alloc_counter.hpp"
#include "quadmpc/dynamics/center_of_mass.hpp"
#include "quadmpc/dynamics/contact_dynamics.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "test_paths.hpp"

namespace quadmpc::daemon {
namespace {

class MpcPlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_ = loadDaemonConfig(test::source_path("config/q12.yaml"));
    model_ = std::make_shared<const dynamics::Model>(buildRobotModel(config_));
    planner_ = std::make_unique<MpcPlanner>(model_, config_);
    policy_ = std::make_unique<Policy>();
    const Eigen::VectorXd x = standingState(config_, *model_);
    estimate_.t_ns = 1'000'000'000;
    estimate_.q = x.head(kNq);
    estimate_.v = x.tail(kNv);
    estimate_.safety_state = static_cast<std::uint8_t>(SafetyState::Stand);
    command_.gait.mode = dds::Mode::kStand;
    command_.gait.body_height = config_.gaits.body_height;
    command_.gait.step_height = config_.gaits.step_height;
    command_.velocity_timeout_s = 1e9;
  }
  bool plan(std::int64_t dt_ns = 10'000'000) {
    estimate_.t_ns += dt_ns;
    ++estimate_.tick;
    return planner_->plan(estimate_, command_, *policy_);
  }
  void locomote(double vx) {
    estimate_.safety_state = static_cast<std::uint8_t>(SafetyState::Locomote);
    command_.gait.mode = dds::Mode::kLocomote;
    command_.gait.gait = dds::Gait::kTrot;
    command_.velocity.vx = vx;
    command_.has_velocity = true;
    command_.velocity_stamp_ns = estimate_.t_ns;
  }

  DaemonConfig config_;
  std::shared_ptr<const dynamics::Model> model_;
  std::unique_ptr<MpcPlanner> planner_;
  std::unique_ptr<Policy> policy_;
  EstimateSnapshot estimate_;
  dds::CommandSnapshot command_;
};

// A warm start is dropped only after kStuckSolves solves in a row with gaps above kStuckGap; a
// solve that closes them starts the count again.
TEST(StuckWarmStart, DropsAfterARunOfOpenGapsOnly) {
  StuckWarmStart stuck;
  for (int i = 0; i < kStuckSolves - 1; ++i) EXPECT_FALSE(stuck.drop(10.0)) << i;
  EXPECT_FALSE(stuck.drop(0.0));  // closed: the run starts again
  for (int i = 0; i < kStuckSolves - 1; ++i) EXPECT_FALSE(stuck.drop(kStuckGap + 0.1)) << i;
  EXPECT_TRUE(stuck.drop(kStuckGap + 0.1));
  EXPECT_FALSE(stuck.drop(kStuckGap + 0.1));  // counted afresh after a drop
  stuck.reset();
  for (int i = 0; i < kStuckSolves - 1; ++i) EXPECT_FALSE(stuck.drop(kStuckGap * 2)) << i;
  EXPECT_FALSE(stuck.drop(kStuckGap));  // at the threshold is not above it
}

TEST_F(MpcPlannerTest, StandingPolicyHoldsTheRobotsWeight) {
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(plan());
  const Policy& p = *policy_;
  ASSERT_TRUE(p.wellFormed());
  EXPECT_EQ(p.n, config_.solver.knots);
  EXPECT_EQ(p.dt, config_.solver.dt);
  EXPECT_EQ(p.t0_ns, estimate_.t_ns);
  EXPECT_EQ(p.seq, 5u);
  for (int k = 0; k < p.n; ++k) EXPECT_EQ(p.contacts[k], kAllFeet);
  // The planned torques hold the robot: in the contact dynamics (computed here, not by the
  // solver) the base barely accelerates and the feet carry m·g.
  dynamics::Data data(*model_);
  dynamics::ContactSet feet;
  feet.frame = dynamics::ReferenceFrame::LocalWorldAligned;
  dynamics::forwardKinematics(*model_, data, estimate_.q);
  for (const auto& name : config_.robot.feet) {
    const int id = model_->frameId(name);
    feet.add(id, dynamics::updateFramePlacement(*model_, data, id).p);
  }
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(kNv);
  tau.tail(kNu) = p.us[0];
  dynamics::contactDynamics(*model_, data, estimate_.q, estimate_.v, tau, feet);
  EXPECT_LT(data.ddq.head<3>().norm(), 0.5) << data.ddq.head<6>().transpose();
  double vertical = 0.0;
  for (int f = 0; f < 4; ++f) vertical += data.lambda[3 * f + 2];
  EXPECT_NEAR(vertical, dynamics::totalMass(*model_) * 9.81, 0.05 * 12.72 * 9.81);
  // The plan stays at the standing pose.
  EXPECT_LT((p.xs[p.n].head<3>() - estimate_.q.head<3>()).norm(), 0.01);
  EXPECT_LT(p.xs[p.n].tail(kNv).norm(), 0.05);
}

TEST_F(MpcPlannerTest, TrotCommandFollowsTheGaitScheduleAndCommand) {
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(plan());
  locomote(0.5);
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(plan());  // 2 s: the velocity ramp is done
  const Policy& p = *policy_;
  EXPECT_EQ(planner_->stats().gait, GaitType::Trot);
  EXPECT_NEAR(planner_->stats().velocity_command.x(), 0.5, 1e-9);
  // Over the horizon, only diagonal pairs (trot, duty 0.6: both pairs in double support in
  // between) and every knot's contacts as the scheduler previews them.
  std::array<ContactMask, kMaxKnots> schedule{};
  planner_->scheduler().contactSchedule(p.dt, p.n, schedule.data());
  int diagonal = 0;
  for (int k = 0; k < p.n; ++k) {
    EXPECT_EQ(p.contacts[k], schedule[k]) << k;
    const ContactMask c = p.contacts[k];
    EXPECT_TRUE(c == kAllFeet || c == 0b1001 || c == 0b0110) << int{c};
    diagonal += c != kAllFeet;
  }
  EXPECT_GT(diagonal, p.n / 2);
  // The plan moves forward at about the command (its base x over the horizon).
  const double advance = p.xs[p.n][0] - p.xs[0][0];
  EXPECT_GT(advance / (p.n * p.dt), 0.2);
}

// The knot at which foot f next touches down after a swing (n: none in the horizon).
int touchdownKnot(const Policy& p, int f) {
  int k = 0;
  while (k < p.n && inContact(p.contacts[k], f)) ++k;
  if (k == p.n) return p.n;
  while (k < p.n && !inContact(p.contacts[k], f)) ++k;
  return k;
}

TEST_F(MpcPlannerTest, CommandedStepPeriodAndDutyFactorChangeTheSchedule) {
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(plan());
  locomote(0.3);
  for (int i = 0; i < 30; ++i) ASSERT_TRUE(plan());
  command_.gait.step_period = 0.4;
  command_.gait.duty_factor = 0.5;
  for (int i = 0; i < 100; ++i) ASSERT_TRUE(plan());  // 1 s: past the cycle boundary
  const Gait& trot = planner_->scheduler().gaitTable(GaitType::Trot);
  EXPECT_EQ(trot.period_s, 0.4);
  EXPECT_EQ(trot.duty, 0.5);
  // Duty 0.5: no double support left, and the pairs alternate every 0.2 s (20 knots).
  const Policy& p = *policy_;
  int last_switch = -1, switches = 0;
  for (int k = 0; k < p.n; ++k) {
    EXPECT_TRUE(p.contacts[k] == 0b1001 || p.contacts[k] == 0b0110)
        << k << ": " << int{p.contacts[k]};
    if (k > 0 && p.contacts[k] != p.contacts[k - 1]) {
      if (last_switch >= 0) {
        EXPECT_EQ(k - last_switch, 20);
      }
      last_switch = k;
      ++switches;
    }
  }
  EXPECT_GE(switches, 2);
}

// The swing arcs land where the foothold planner puts the feet: the capture-point term moves a
// foothold by √(h/g)·Δv for a velocity error Δv (the Raibert term follows the command), here
// against two planners that differ only in the estimated velocity of their last plan.
TEST_F(MpcPlannerTest, FootholdsFollowTheEstimatedVelocityWithTheCapturePointTerm) {
  // Without the velocity trim, which would give the two planners different commands.
  config_.gaits.velocity_trim_gain = 0.0;
  planner_ = std::make_unique<MpcPlanner>(model_, config_);
  MpcPlanner other(model_, config_);
  Policy other_policy;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(plan());
    ASSERT_TRUE(other.plan(estimate_, command_, other_policy));
  }
  locomote(0.5);
  for (int i = 0; i < 60; ++i) {
    estimate_.v[0] = 0.5;
    ASSERT_TRUE(plan());
    ASSERT_TRUE(other.plan(estimate_, command_, other_policy));
  }
  const double dv = 0.2;
  estimate_.v[0] = 0.5;
  ASSERT_TRUE(plan());
  estimate_.v[0] = 0.5 + dv;
  ASSERT_TRUE(other.plan(estimate_, command_, other_policy));

  const double k = std::sqrt(config_.gaits.body_height / 9.81);
  int checked = 0;
  for (int f = 0; f < kNumFeet; ++f) {
    const int td = touchdownKnot(*policy_, f);
    ASSERT_EQ(td, touchdownKnot(other_policy, f));
    if (td == 0 || td >= policy_->n) continue;
    const Eigen::Vector3d a = planner_->problem().swingTarget(td - 1, f);
    const Eigen::Vector3d b = other.problem().swingTarget(td - 1, f);
    EXPECT_NEAR(b.x() - a.x(), k * dv, 1e-9) << f;
    EXPECT_NEAR(b.y() - a.y(), 0.0, 1e-9) << f;
    // On the ground (the foot frame a foot radius above it).
    EXPECT_NEAR(a.z(), config_.robot.foot_radius, 0.01) << f;
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST_F(MpcPlannerTest, ReplanningIsWarmAndDoesNotAllocate) {
  locomote(0.3);
  ASSERT_TRUE(plan());
  EXPECT_FALSE(planner_->stats().warm);
  ASSERT_TRUE(plan());  // the first warm plan sizes nothing new, but let it settle once more
  std::uint64_t allocations = 0;
  for (int i = 0; i < 30; ++i) {
    // Elapsed times that are not whole knots, as on the robot.
    test::AllocationScope scope;
    ASSERT_TRUE(plan(7'300'000));
    allocations += scope.allocations();
    EXPECT_TRUE(planner_->stats().warm);
  }
  EXPECT_EQ(allocations, 0u);
}

// ProxDDP (solver.method: proxddp): warm in primal and dual, the multipliers shifted with the
// knots by the elapsed time's whole knots (the fraction carried to the next plan), no
// allocation, and the plan's constraint violation reported.
TEST_F(MpcPlannerTest, ProxDdpReplansWarmWithShiftedMultipliersWithoutAllocating) {
  config_.solver.method = SolverMethod::kProxDdp;
  config_.solver.constraints.cone_facets = 8;
  config_.solver.constraints.torque_limits = true;
  planner_ = std::make_unique<MpcPlanner>(model_, config_);
  ASSERT_NE(planner_->proxddp(), nullptr);
  locomote(0.3);
  ASSERT_TRUE(plan());
  ASSERT_TRUE(plan());
  std::uint64_t allocations = 0;
  const std::uint64_t updates = planner_->proxddp()->multiplierUpdates();
  for (int i = 0; i < 30; ++i) {
    test::AllocationScope scope;
    ASSERT_TRUE(plan(7'300'000));
    allocations += scope.allocations();
    EXPECT_TRUE(planner_->stats().warm);
    EXPECT_TRUE(std::isfinite(planner_->stats().constraint_violation));
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(planner_->proxddp()->multiplierUpdates(), updates);
  EXPECT_DOUBLE_EQ(planner_->stats().mu, config_.solver.proxddp.mu_init);
  // 30 plans 7.3 ms apart moved the multipliers by the 21 whole knots of 219 ms.
  // (plus the one knot of the warm 10 ms plan before them: the first plan was cold).
  EXPECT_EQ(planner_->multiplierShiftTotal(), 21 + 1);
}

TEST_F(MpcPlannerTest, AWalkStretchesTheHorizonOverItsCycleWarmAndWithoutAllocating) {
  ASSERT_TRUE(plan());
  EXPECT_DOUBLE_EQ(planner_->dt(), config_.solver.dt);  // standing
  locomote(0.2);
  command_.gait.gait = dds::Gait::kWalk;
  ASSERT_TRUE(plan());
  // The walk's 1 s cycle (two 0.5 s steps) over 50 knots.
  const double cycle = planner_->scheduler().gaitTable(GaitType::Walk).period_s;
  EXPECT_DOUBLE_EQ(cycle, 2.0 * config_.gaits.step_period);
  EXPECT_DOUBLE_EQ(planner_->dt(), cycle / config_.solver.knots);
  EXPECT_DOUBLE_EQ(policy_->dt, planner_->dt());
  EXPECT_TRUE(planner_->stats().warm);  // re-spaced, not restarted
  std::uint64_t allocations = 0;
  for (int i = 0; i < 20; ++i) {
    test::AllocationScope scope;
    ASSERT_TRUE(plan());
    allocations += scope.allocations();
    EXPECT_TRUE(planner_->stats().warm);
  }
  EXPECT_EQ(allocations, 0u);
  // Back to the trot: its 0.5 s cycle fits the solver's own spacing again, once the walk's
  // current cycle has ended.
  command_.gait.gait = dds::Gait::kTrot;
  for (int i = 0; i < 120; ++i) ASSERT_TRUE(plan());
  EXPECT_EQ(planner_->scheduler().gait(), GaitType::Trot);
  EXPECT_DOUBLE_EQ(planner_->dt(), config_.solver.dt);
  EXPECT_TRUE(planner_->stats().warm);
}

TEST_F(MpcPlannerTest, TheVelocityTrimIntegratesTheShortfallUpToItsBound) {
  ASSERT_TRUE(plan());
  locomote(0.5);
  // The estimate stays at 0.3 m/s while 0.5 is asked for: the trim grows by gain × 0.2 m/s per
  // second once the rate limiter has reached the command, and stops at limit × 0.5 m/s.
  for (int i = 0; i < 400; ++i) {
    estimate_.v[0] = 0.3;
    ASSERT_TRUE(plan());
  }
  const double bound = config_.gaits.velocity_trim_limit * 0.5;
  EXPECT_GT(config_.gaits.velocity_trim_gain, 0.0);
  EXPECT_NEAR(planner_->stats().velocity_trim.x(), bound, 1e-12);
  EXPECT_NEAR(planner_->stats().velocity_trim.y(), 0.0, 1e-12);
  EXPECT_NEAR(planner_->stats().velocity_command.x(), 0.5, 1e-12);  // the command itself
  // At the commanded speed the trim holds where it is; standing clears it.
  const double held = planner_->stats().velocity_trim.x();
  estimate_.v[0] = 0.5;
  ASSERT_TRUE(plan());
  EXPECT_NEAR(planner_->stats().velocity_trim.x(), held, 1e-12);
  command_.gait.mode = dds::Mode::kStand;
  ASSERT_TRUE(plan());
  EXPECT_EQ(planner_->stats().velocity_trim.x(), 0.0);
}

TEST_F(MpcPlannerTest, EachGaitIsHeldToItsOwnTopSpeed) {
  ASSERT_TRUE(plan());
  locomote(config_.commands.max_forward_speed);
  command_.gait.gait = dds::Gait::kWalk;
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(plan());
  const double walk_top = config_.gaits.max_speed[static_cast<int>(GaitType::Walk)];
  EXPECT_NEAR(walk_top, 0.45 * config_.commands.max_forward_speed, 1e-12);  // derived
  EXPECT_NEAR(planner_->stats().velocity_command.x(), walk_top, 1e-12);
}

TEST_F(MpcPlannerTest, ABrokenEstimateIsNeverPublishedAndTheNextPlanStartsCold) {
  ASSERT_TRUE(plan());
  estimate_.v[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(plan());
  EXPECT_FALSE(planner_->stats().finite);
  EXPECT_EQ(policy_->n, 0);  // not well formed: the handoff must not carry it
  EXPECT_FALSE(policy_->wellFormed());
  estimate_.v[7] = 0.0;
  EXPECT_TRUE(plan());
  EXPECT_FALSE(planner_->stats().warm);
  EXPECT_TRUE(policy_->wellFormed());
}

// Stand-ups from the sitting pose seen through a noisy estimator (joint angles ±0.05 rad, joint
// velocities off by several rad/s, the base's vertical velocity by more than 1 m/s): now and then a
// warm start diverges and a plan is refused, but the next plan must be good again. Before the
// dynamics restored their work space after a non-finite call, one diverged plan made every later
// plan NaN (133 of these 1000 were).
TEST_F(MpcPlannerTest, ANoisyStandUpNeverLeavesThePlannerStuck) {
  const Eigen::VectorXd standing = standingState(config_, *model_);
  Eigen::VectorXd sitting = standing.head(kNq);
  for (int j = 0; j < model_->nj(); ++j) {
    const auto it = config_.safety.sitting_joints.find(model_->joint_names[j]);
    if (it != config_.safety.sitting_joints.end()) sitting[7 + j] = it->second;
  }
  {  // the base lowered until the lowest foot touches the ground
    dynamics::Data data(*model_);
    dynamics::forwardKinematics(*model_, data, sitting);
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& foot : config_.robot.feet) {
      lowest = std::min(lowest,
                        dynamics::updateFramePlacement(*model_, data, model_->frameId(foot)).p.z());
    }
    sitting[2] -= lowest;
  }
  estimate_.safety_state = static_cast<std::uint8_t>(SafetyState::StandUp);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  int refused = 0, plans = 0;
  bool previous_refused = false;
  for (int run = 0; run < 4; ++run) {
    planner_ = std::make_unique<MpcPlanner>(model_, config_);
    Eigen::VectorXd q_previous = sitting;
    for (int i = 0; i < 250; ++i) {
      const double s = std::min(1.0, i / 200.0), blend = s * s * (3.0 - 2.0 * s);
      Eigen::VectorXd q = sitting + blend * (standing.head(kNq) - sitting);
      for (int j = 0; j < kNumJoints; ++j) q[7 + j] += 0.05 * noise(rng);
      q[2] += 0.01 * noise(rng);
      q.segment<4>(3) =
          Eigen::Vector4d(0.03 * noise(rng), 0.03 * noise(rng), 0.02 * noise(rng), 1.0)
              .normalized();
      Eigen::VectorXd v = Eigen::VectorXd::Zero(kNv);
      for (int j = 0; j < kNumJoints; ++j) {
        v[6 + j] = (q[7 + j] - q_previous[7 + j]) / 0.01 + 0.3 * noise(rng);
      }
      for (int j = 0; j < 6; ++j) v[j] = 0.1 * noise(rng);
      v[2] += (q[2] - q_previous[2]) / 0.01;  // the height noise differentiated: ±1.4 m/s
      q_previous = q;
      estimate_.q = q;
      estimate_.v = v;
      const bool ok = plan(10'000'000 + static_cast<std::int64_t>(std::abs(noise(rng)) * 5e6));
      ++plans;
      if (!ok) {
        ++refused;
        EXPECT_FALSE(previous_refused)
            << "two refused plans in a row, run " << run << " step " << i;
        EXPECT_EQ(policy_->n, 0);
      }
      previous_refused = !ok;
    }
  }
  EXPECT_EQ(plans, 1000);
  EXPECT_LE(refused, 10) << "refused plans";
}

TEST_F(MpcPlannerTest, StandsWhenTheSafetyMachineIsNotLocomoting) {
  command_.gait.mode = dds::Mode::kLocomote;  // asked for, but the machine is in STAND
  command_.gait.gait = dds::Gait::kTrot;
  command_.velocity.vx = 0.5;
  command_.has_velocity = true;
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(plan());
  EXPECT_EQ(planner_->stats().gait, GaitType::Stand);
  EXPECT_EQ(planner_->stats().velocity_command.norm(), 0.0);
  for (int k = 0; k < policy_->n; ++k) EXPECT_EQ(policy_->contacts[k], kAllFeet);
}

TEST_F(MpcPlannerTest, HorizonLongerThanAPolicyIsRefused) {
  DaemonConfig c = config_;
  c.solver.knots = kMaxKnots + 1;
  EXPECT_THROW(MpcPlanner(model_, c), std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::daemon

namespace quadmpc::daemon {
namespace {

TEST(HorizonKnotDt, CoversTheGaitCycleBetweenTheSolverDtAndItsCeiling) {
  EXPECT_DOUBLE_EQ(horizonKnotDt(0.01, 50, 0.5), 0.01);  // a 0.5 s trot fits 50 × 0.01 s
  EXPECT_DOUBLE_EQ(horizonKnotDt(0.01, 50, 0.3), 0.01);  // never finer than solver.dt
  EXPECT_DOUBLE_EQ(horizonKnotDt(0.01, 50, 1.0), 0.02);  // a 1 s walk: 50 × 0.02 s
  EXPECT_DOUBLE_EQ(horizonKnotDt(0.01, 50, 3.0), kMaxKnotDt);
  EXPECT_DOUBLE_EQ(horizonKnotDt(0.03, 50, 0.5), 0.03);  // a coarse solver.dt stays as it is
}

}  // namespace
}  // namespace quadmpc::daemon
