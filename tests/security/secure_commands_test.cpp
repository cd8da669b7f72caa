// Integration under DDS Security, enforced, across processes over real Cyclone DDS: the status
// peer (the daemon's command path, as the robot enclave), quadmpc-ctl in each role, and this
// process watching rt/quadmpc/status as an observer. Who may command is what is tested: an
// operator is obeyed; an observer, a participant without a certificate, one from another
// keystore and one with forged permissions change nothing; the e-stop role stops.
#include <gtest/gtest.h>

#include <quadmpc/dds/participant.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <thread>

#include "support/child_process.hpp"
#include "support/keystore.hpp"
#include "support/status_listener.hpp"

namespace quadmpc::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

constexpr auto kDiscovery = 15s;

// A thief's kit: the observer's real certificate and key, with permissions granting the command
// topics, signed by a permissions CA of the thief's own. It passes its own local checks; the
// robot must refuse it because the permissions are not signed by the robot's CA.
void forgeOperator(const ScratchKeystore& real, const ScratchKeystore& thief) {
  thief.addEnclave("/observer", "operator");
  const std::string from = real.enclaveDir("/observer"), to = thief.enclaveDir("/observer");
  for (const char* f : {"/cert.pem", "/key.pem"})
    fs::copy_file(from + f, to + f, fs::copy_options::overwrite_existing);
  fs::remove(to + "/identity_ca.cert.pem");
  fs::copy_file(real.root() + "/public/identity_ca.cert.pem", to + "/identity_ca.cert.pem");
}

class SecureCommands : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    keys_ = new ScratchKeystore();
    for (const auto& [name, role] : {std::pair{"/robot", "robot"},
                                     {"/operator", "operator"},
                                     {"/operator2", "operator"},
                                     {"/observer", "observer"},
                                     {"/estop", "estop"}})
      keys_->addEnclave(name, role);
    other_ = new ScratchKeystore();
    other_->addEnclave("/operator", "operator");
    thief_ = new ScratchKeystore();
    forgeOperator(*keys_, *thief_);
  }
  static void TearDownTestSuite() {
    delete keys_;
    delete other_;
    delete thief_;
  }

  void SetUp() override {
    dds::SecuritySettings s;
    s.enable = true;
    s.keystore = keys_->root();
    s.enclave = "/observer";
    participant_.emplace(static_cast<dds_domainid_t>(domain_), dds::planSecurity(s));
    status_.emplace(*participant_);
  }

  void startPeer(const std::string& timeout_s = "30") {
    peer_.emplace(std::vector<std::string>{
        QUADMPC_DDS_STATUS_PEER, "--domain", std::to_string(domain_), "--seconds", "60",
        "--timeout", timeout_s, "--keystore", keys_->root(), "--enclave", "/robot"});
    ASSERT_TRUE(status_->next(kDiscovery)) << "the peer's status never reached the observer";
  }

  std::string ctl(const std::string& args, const ScratchKeystore* ks,
                  const std::string& enclave) const {
    std::string command =
        std::string(QUADMPC_CTL) + " " + args + " --domain " + std::to_string(domain_);
    if (ks != nullptr) command += " --keystore " + ks->root() + " --enclave " + enclave;
    return command;
  }
  // The same as an argument vector, for a ChildProcess that runs beside the test (no shell in
  // between, so that killing it kills quadmpc-ctl).
  std::vector<std::string> ctlArgv(const std::string& args, const ScratchKeystore* ks,
                                   const std::string& enclave) const {
    std::vector<std::string> argv;
    std::istringstream words(ctl(args, ks, enclave));
    for (std::string w; words >> w;) argv.push_back(w);
    return argv;
  }
  int runCtl(const std::string& args, const ScratchKeystore* ks, const std::string& enclave,
             std::string* out = nullptr) const {
    return runShell(ctl(args, ks, enclave), out);
  }

  // Over `span`, no status showed a velocity or a rejection: the robot heard nothing.
  void expectNothingChangedFor(std::chrono::milliseconds span) {
    const auto changed = status_->wait_for(
        [](const SeenStatus& s) {
          return s.vx != 0.0 || s.active_mode != 0 || s.estop_latched || s.commands_rejected != 0;
        },
        span);
    EXPECT_FALSE(changed) << "vx " << changed->vx << ", mode " << int(changed->active_mode)
                          << ", rejected " << changed->commands_rejected;
  }

  static ScratchKeystore *keys_, *other_, *thief_;
  int domain_ = unique_domain_id();
  std::optional<dds::Participant> participant_;
  std::optional<StatusListener> status_;
  std::optional<ChildProcess> peer_;
};
ScratchKeystore* SecureCommands::keys_ = nullptr;
ScratchKeystore* SecureCommands::other_ = nullptr;
ScratchKeystore* SecureCommands::thief_ = nullptr;

TEST_F(SecureCommands, AnOperatorIsObeyed) {
  startPeer();
  std::string out;
  ASSERT_EQ(runCtl("walk --vx 0.3 --once --wait 10", keys_, "/operator", &out), 0) << out;
  const auto seen = status_->wait_for([](const SeenStatus& s) { return s.vx == 0.3; }, 10s);
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->active_mode, 4);
  EXPECT_EQ(seen->commands_rejected, 0u);
}

TEST_F(SecureCommands, AnObserverCannotPublishCommands) {
  startPeer();
  std::string out;
  EXPECT_EQ(runCtl("walk --vx 0.3 --once --wait 3", keys_, "/observer", &out), 1) << out;
  EXPECT_NE(out.find("Not Allowed By Security"), std::string::npos) << out;
  EXPECT_EQ(runCtl("estop --wait 3", keys_, "/observer", &out), 1) << out;
  expectNothingChangedFor(2s);
}

TEST_F(SecureCommands, ParticipantsWithoutACertificateOrFromAnotherKeystoreAreNotDiscovered) {
  startPeer();
  std::string out;
  // quadmpc-ctl exits 3 when no daemon is seen within --wait.
  EXPECT_EQ(runCtl("walk --vx 0.3 --once --wait 3", nullptr, "", &out), 3) << out;
  EXPECT_EQ(runCtl("walk --vx 0.3 --once --wait 3", other_, "/operator", &out), 3) << out;
  EXPECT_EQ(runCtl("estop --wait 3", nullptr, "", &out), 3) << out;
  expectNothingChangedFor(2s);
}

TEST_F(SecureCommands, ForgedPermissionsOnAStolenCertificateAreRefused) {
  startPeer();
  std::string out;
  // The forger passes its own checks and creates its writers...
  ASSERT_TRUE(dds::checkEnclave(
                  [&] {
                    dds::SecuritySettings s;
                    s.enable = true;
                    s.keystore = thief_->root();
                    s.enclave = "/observer";
                    return s;
                  }(),
                  std::time(nullptr))
                  .empty());
  // ...but the robot never matches it.
  EXPECT_EQ(runCtl("walk --vx 0.3 --once --wait 4", thief_, "/observer", &out), 3) << out;
  expectNothingChangedFor(2s);
}

TEST_F(SecureCommands, TheEstopRoleStopsTheRobotAndMayClearIt) {
  startPeer();
  std::string out;
  ASSERT_EQ(runCtl("estop --reason test --wait 10", keys_, "/estop", &out), 0) << out;
  ASSERT_TRUE(status_->wait_for([](const SeenStatus& s) { return s.estop_latched; }, 10s));
  // The e-stop role may not command anything else.
  EXPECT_EQ(runCtl("walk --vx 0.3 --once --wait 3", keys_, "/estop", &out), 1) << out;
  ASSERT_EQ(runCtl("clear-estop --wait 10", keys_, "/estop", &out), 0) << out;
  ASSERT_TRUE(status_->wait_for([](const SeenStatus& s) { return !s.estop_latched; }, 10s));
}

TEST_F(SecureCommands, ASecondOperatorIsRefusedWhileTheFirstHoldsTheLease) {
  startPeer();
  ChildProcess first(ctlArgv("walk --vx 0.3 --duration 6 --wait 10", keys_, "/operator"));
  ASSERT_TRUE(status_->wait_for([](const SeenStatus& s) { return s.vx == 0.3; }, 15s));
  std::string out;
  ASSERT_EQ(runCtl("walk --vx -0.2 --once --wait 10", keys_, "/operator2", &out), 0)
      << "delivered; the robot decides: " << out;
  const auto refused =
      status_->wait_for([](const SeenStatus& s) { return s.commands_rejected >= 1; }, 10s);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->vx, 0.3);
  EXPECT_NE(refused->last_rejection.find("holds the command lease"), std::string::npos)
      << refused->last_rejection;
  // The e-stop is never subject to the lease.
  ASSERT_EQ(runCtl("estop --wait 10", keys_, "/estop", &out), 0) << out;
  ASSERT_TRUE(status_->wait_for([](const SeenStatus& s) { return s.estop_latched; }, 10s));
  ASSERT_EQ(runCtl("clear-estop --wait 10", keys_, "/estop", &out), 0) << out;
  // Once the first operator has left, the second takes over at once.
  EXPECT_EQ(first.wait(20s), 0);
  ASSERT_EQ(runCtl("walk --vx -0.2 --once --wait 10", keys_, "/operator2", &out), 0) << out;
  EXPECT_TRUE(status_->wait_for([](const SeenStatus& s) { return s.vx == -0.2; }, 10s));
}

TEST_F(SecureCommands, ExpiredPermissionsAreRefusedAtStart) {
  keys_->addEnclave("/robot_expired", "robot",
                    "--not-before " + utcFromNow(-7200) + " --not-after " + utcFromNow(-60));
  std::string out;
  const int rc =
      runShell(std::string(QUADMPC_DDS_STATUS_PEER) + " --domain " + std::to_string(domain_) +
                   " --seconds 5 --keystore " + keys_->root() + " --enclave /robot_expired",
               &out);
  EXPECT_EQ(rc, 3) << out;
  EXPECT_NE(out.find("permissions.p7s: the permissions expired"), std::string::npos) << out;
  // And quadmpc-ctl likewise, rather than running open.
  keys_->addEnclave("/operator_expired", "operator",
                    "--not-before " + utcFromNow(-7200) + " --not-after " + utcFromNow(-60));
  EXPECT_EQ(runCtl("stand --wait 1", keys_, "/operator_expired", &out), 1) << out;
  EXPECT_NE(out.find("expired"), std::string::npos) << out;
}

TEST_F(SecureCommands, PermissionsThatExpireWhileRunningLoseAccess) {
  // Valid for 12 s from now; the robot times a silent commander out after 0.5 s.
  const auto expiry = std::chrono::system_clock::from_time_t(std::time(nullptr) + 12);
  const std::string not_after = utcFromNow(12);  // the same whole second as `expiry`
  keys_->addEnclave("/operator_brief", "operator",
                    "--not-before " + utcFromNow(-60) + " --not-after " + not_after);
  startPeer("0.5");
  ChildProcess walker(ctlArgv("walk --vx 0.3 --duration 40 --wait 10", keys_, "/operator_brief"));
  ASSERT_TRUE(status_->wait_for([](const SeenStatus& s) { return s.vx == 0.3; }, 15s));
  // After the expiry the walker's samples no longer reach the robot: its velocity times out.
  const auto stopped = status_->wait_for(
      [](const SeenStatus& s) { return s.velocity_timed_out && s.vx == 0.0; }, 30s);
  ASSERT_TRUE(stopped) << "the commander kept access after its permissions expired";
  std::printf("access lost %.1f s after the permissions expired (velocity timeout 0.5 s)\n",
              std::chrono::duration<double>(std::chrono::system_clock::now() - expiry).count());
  EXPECT_GT(std::chrono::system_clock::now(), expiry) << "stopped before the expiry";
  // And it stays stopped while the walker goes on publishing.
  EXPECT_FALSE(status_->wait_for([](const SeenStatus& s) { return s.vx != 0.0; }, 3s));
}

}  // namespace
}  // namespace quadmpc::test
