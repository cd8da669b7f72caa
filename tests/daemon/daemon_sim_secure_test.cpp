// quadmpcd, quadmpc-sim and quadmpc-ctl under DDS Security, enforced, as real-time processes:
// every one of them takes its enclave from ROS 2's variables (the robot's for the daemon and
// the simulator, the operator's for quadmpc-ctl, the observer's for this test's readers), and
// the robot stands and trots as it does without security. A participant without a certificate
// finds no daemon to command; the estop role damps it, an observer cannot.
#include <signal.h>
#include <stdlib.h>

#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "daemon_sim_session.hpp"
#include "support/keystore.hpp"

namespace {

using namespace std::chrono_literals;

class DaemonWithSimSecured : public quadmpc::test::DaemonSimSession {
 protected:
  void SetUp() override {
    for (const auto& [name, role] : {std::pair{"/robot", "robot"},
                                     {"/operator", "operator"},
                                     {"/observer", "observer"},
                                     {"/estop", "estop"}})
      keys_.addEnclave(name, role);
    // Cyclone's access control takes domain ids up to 230; the test runs alone (SERIAL), and
    // tests/sim's 201..230 never run beside it.
    domains_ = {226, 230};
    setenv("ROS_SECURITY_ENABLE", "true", 1);
    setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
    setenv("ROS_SECURITY_KEYSTORE", keys_.root().c_str(), 1);
    DaemonSimSession::SetUp();
  }
  void TearDown() override {
    for (const char* v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE"})
      unsetenv(v);
  }
  quadmpc::test::ScratchKeystore keys_;
};

TEST_F(DaemonWithSimSecured, StandsAndTrotsAsWithoutSecurity) {
  ASSERT_TRUE(participant_->secure());
  auto sim = startSim();
  auto daemon = startDaemon();
  standUnderMpc(*sim, *daemon);
  if (HasFatalFailure()) return;
  EXPECT_NE(daemon->output().find("DDS Security: enclave /robot"), std::string::npos)
      << logs(*sim, *daemon);

  // An open participant (no certificate) sees no daemon and changes nothing.
  std::string out;
  const int open = quadmpc::test::runShell(
      std::string("ROS_SECURITY_ENABLE=false ") + QUADMPC_CTL_PROGRAM + " damp --wait 3", &out);
  EXPECT_EQ(open, 3) << out;
  waitFor([&] { return mode_ != kModeStand; }, 2s);
  ASSERT_EQ(mode_, kModeStand) << "an open participant's damp was obeyed\n" << logs(*sim, *daemon);

  auto walker = walk({"--vx", "0.4", "--duration", "40"});
  ASSERT_TRUE(waitFor([&] { return mode_ == kModeLocomote; }, 20s)) << logs(*sim, *daemon);
  const auto settle = record(4s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  const auto s = record(12s, kModeLocomote);
  ASSERT_FALSE(left_mode_) << logs(*sim, *daemon);
  walker->signal(SIGINT);
  walker->wait(10s);
  const Means m = means(s);
  std::printf(
      "secured trot at 0.4 m/s: mean forward %.3f m/s, height %.3f..%.3f m, solver %.0f Hz\n",
      m.v_forward, m.z_min, m.z_max, solver_rate_);
  EXPECT_LT(std::abs(m.v_forward - 0.4), 0.04);
  EXPECT_GT(std::min(means(settle).z_min, m.z_min), 0.2);  // no fall
  EXPECT_EQ(fault_mask_, 0u) << reasons_;

  // The e-stop: an observer may not send it; the estop role damps the robot at once.
  EXPECT_EQ(ctl({"estop", "--enclave", "/observer", "--wait", "3"}), 1);
  waitFor([&] { return mode_ == kModeFault; }, 1s);
  EXPECT_NE(mode_, kModeFault) << "an observer's e-stop was obeyed";
  ASSERT_EQ(ctl({"estop", "--enclave", "/estop", "--reason", "secured"}), 0);
  EXPECT_TRUE(waitFor([&] { return mode_ == kModeFault; }, 10s)) << logs(*sim, *daemon);
  EXPECT_NE(reasons_.find("estop"), std::string::npos) << reasons_;
}

}  // namespace
