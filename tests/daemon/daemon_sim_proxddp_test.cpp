// quadmpcd with ProxDDP as its MPC (solver.method: proxddp) driving the simulated q12 as real
// processes on a slippery floor (friction 0.35, the planner's cone at 0.3): it stands, trots at
// the commanded speed without a fault and stands again. The lockstep tests compare it with
// Box-FDDP on simulated time; this one has the solver thread's real timing.
#include "daemon_sim_session.hpp"

namespace {

using namespace std::chrono_literals;

class DaemonWithSimProxDdp : public quadmpc::test::DaemonSimSession {
 protected:
  DaemonWithSimProxDdp() : DaemonSimSession("q12", "0.5") {
    config_edits_ = {{"friction: 0.8    # ground sliding friction", "friction: 0.35"}};
    daemon_settings_ = {"solver.method=proxddp", "solver.friction_coefficient=0.3",
                        "solver.constraints.cone_facets=8"};
  }
};

TEST_F(DaemonWithSimProxDdp, TrotsOnASlipperyFloor) {
  const double h = standing_height_;
  auto sim = startSim();
  ASSERT_TRUE(waitFor([&] { return have_truth_; }, 30s)) << sim->output();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  const double vx = 0.4;
  auto walker = walk({"--gait", "trot", "--vx", "0.4", "--duration", "30"});
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 20s)) << logs(*sim, *daemon);
  record(2s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << "mode " << int{mode_} << ": " << reasons_ << logs(*sim, *daemon);
  const auto trot = record(6s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << "mode " << int{mode_} << ": " << reasons_ << logs(*sim, *daemon);
  const auto t = means(trot);
  std::printf(
      "q12 proxddp trot at %.2f m/s on friction 0.35: forward %.3f m/s, height "
      "%.3f..%.3f m, tilt < %.3f rad, solver %.0f Hz\n",
      vx, t.v_forward, t.z_min, t.z_max, t.tilt_max, solver_rate_);
  EXPECT_LT(std::abs(t.v_forward - vx), 0.2 * vx);
  EXPECT_GT(t.z_min, 0.8 * h);
  EXPECT_EQ(fault_mask_, 0u) << reasons_;
  walker->signal(SIGINT);
  EXPECT_EQ(walker->wait(10s), 0);
  ASSERT_EQ(ctl({"stand"}), 0);
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeStand; }, 15s)) << logs(*sim, *daemon);
  EXPECT_EQ(daemon->output().find("-> DAMPING"), std::string::npos) << daemon->output();
  EXPECT_NE(daemon->output().find("proxddp"), std::string::npos)
      << "the daemon should name its solver method at start-up";
  daemon->signal(SIGTERM);
  EXPECT_EQ(daemon->wait(20s), 0) << logs(*sim, *daemon);
}

}  // namespace
