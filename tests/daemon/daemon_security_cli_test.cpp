// quadmpcd under DDS Security, as a process: the `security:` section and ROS 2's variables, and
// failing closed (a one-line reason and exit 1) when the enclave is missing, expired or broken.
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "child_process.hpp"
#include "support/keystore.hpp"
#include "test_paths.hpp"

namespace {

using namespace std::chrono_literals;
using quadmpc::test::Child;
using quadmpc::test::ScratchKeystore;

class QuadmpcdSecurity : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* v : {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY", "ROS_SECURITY_KEYSTORE",
                          "ROS_SECURITY_ENCLAVE_OVERRIDE"})
      unsetenv(v);
    keys_.addEnclave("/robot", "robot");
    dir_ = std::filesystem::path(keys_.root()).parent_path();
  }

  // config/q12.yaml with its URDF path made absolute and `security` appended.
  std::string config(const std::string& security) const {
    std::ifstream in(quadmpc::test::source_path("config/q12.yaml"));
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const std::string urdf = "urdf: robots/q12/robot.urdf";
    s.replace(s.find(urdf), urdf.size(),
              "urdf: " + quadmpc::test::source_path("config/robots/q12/robot.urdf"));
    const auto path = (dir_ / "q12-secure.yaml").string();
    std::ofstream(path) << s << "\n" << security;
    return path;
  }

  struct Run {
    int status;
    std::string output;
  };
  Run quadmpcd(const std::vector<std::string>& args) const {
    std::vector<std::string> argv = {QUADMPCD_PROGRAM};
    argv.insert(argv.end(), args.begin(), args.end());
    Child c(argv, (dir_ / "quadmpcd.log").string());
    const int status = c.wait(60s);
    return {status, c.output()};
  }

  ScratchKeystore keys_;
  std::filesystem::path dir_;
};

TEST_F(QuadmpcdSecurity, CheckAcceptsAGoodEnclaveAndSaysSo) {
  const auto r = quadmpcd(
      {"--config", config("security:\n  keystore: keystore\n  enclave: /robot\n"), "--check"});
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("DDS Security enclave /robot"), std::string::npos) << r.output;
  const auto open = quadmpcd({"--config", config(""), "--check"});
  EXPECT_NE(open.output.find("DDS Security off"), std::string::npos) << open.output;
}

TEST_F(QuadmpcdSecurity, CheckReportsAMissingKeystoreAndABadKey) {
  auto r = quadmpcd({"--config", config("security:\n  keystore: nowhere\n"), "--check"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("nowhere does not exist (create it: quadmpc-keys create"),
            std::string::npos)
      << r.output;
  std::filesystem::remove(keys_.enclaveDir("/robot") + "/key.pem");
  r = quadmpcd({"--config", config("security:\n  keystore: keystore\n"), "--check"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("key.pem: missing"), std::string::npos) << r.output;
}

TEST_F(QuadmpcdSecurity, ASecuritySectionWithUnknownKeysIsAConfigError) {
  const auto r = quadmpcd(
      {"--config", config("security:\n  keystore: keystore\n  enforcing: true\n"), "--check"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("security.enforcing"), std::string::npos) << r.output;
}

TEST_F(QuadmpcdSecurity, RefusesToStartWithExpiredPermissionsFromTheRos2Variables) {
  keys_.addEnclave("/old_robot", "robot",
                   "--not-before " + quadmpc::test::utcFromNow(-7200) + " --not-after " +
                       quadmpc::test::utcFromNow(-60));
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  setenv("ROS_SECURITY_KEYSTORE", keys_.root().c_str(), 1);
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/old_robot", 1);
  const auto r = quadmpcd({"--config", config("")});  // a real start, not --check
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("the permissions expired"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("refusing to start"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("ready"), std::string::npos) << "it must not have started";
}

}  // namespace
