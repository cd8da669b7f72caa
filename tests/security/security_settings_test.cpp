// Where the settings come from: ROS 2's variables mean here what they mean to a ROS 2 node.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <quadmpc/dds/security.hpp>

namespace quadmpc::dds {
namespace {

class SecurityEnvironment : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* v : kVariables) unsetenv(v);
  }
  void TearDown() override { SetUp(); }
  static constexpr const char* kVariables[] = {"ROS_SECURITY_ENABLE", "ROS_SECURITY_STRATEGY",
                                               "ROS_SECURITY_KEYSTORE",
                                               "ROS_SECURITY_ENCLAVE_OVERRIDE"};
};

TEST_F(SecurityEnvironment, OffUnlessEnableIsExactlyTrue) {
  EXPECT_FALSE(securityFromEnvironment("/robot").enable);
  setenv("ROS_SECURITY_ENABLE", "TRUE", 1);  // ROS 2 compares case-sensitively
  EXPECT_FALSE(securityFromEnvironment("/robot").enable);
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  EXPECT_TRUE(securityFromEnvironment("/robot").enable);
}

TEST_F(SecurityEnvironment, EnforceOnlyForTheEnforceStrategy) {
  setenv("ROS_SECURITY_ENABLE", "true", 1);
  EXPECT_FALSE(securityFromEnvironment("/robot").enforce);
  setenv("ROS_SECURITY_STRATEGY", "Permissive", 1);
  EXPECT_FALSE(securityFromEnvironment("/robot").enforce);
  setenv("ROS_SECURITY_STRATEGY", "Enforce", 1);
  EXPECT_TRUE(securityFromEnvironment("/robot").enforce);
}

TEST_F(SecurityEnvironment, TheOverrideReplacesTheProgramsEnclave) {
  setenv("ROS_SECURITY_KEYSTORE", "/keys", 1);
  EXPECT_EQ(securityFromEnvironment("/robot").enclave, "/robot");
  setenv("ROS_SECURITY_ENCLAVE_OVERRIDE", "/team/robot2", 1);
  const auto s = securityFromEnvironment("/robot");
  EXPECT_EQ(s.enclave, "/team/robot2");
  EXPECT_EQ(enclaveFiles(s.keystore, s.enclave).certificate, "/keys/enclaves/team/robot2/cert.pem");
}

TEST_F(SecurityEnvironment, CommandLineOptionsEnableAndEnforce) {
  auto s = securityFromCommandLine("/k", "/observer", "/operator");
  EXPECT_TRUE(s.enable);
  EXPECT_TRUE(s.enforce);
  EXPECT_EQ(s.keystore, "/k");
  EXPECT_EQ(s.enclave, "/observer");
  // An --enclave alone takes the keystore from the environment.
  setenv("ROS_SECURITY_KEYSTORE", "/env-keys", 1);
  s = securityFromCommandLine("", "/estop", "/operator");
  EXPECT_TRUE(s.enable);
  EXPECT_EQ(s.keystore, "/env-keys");
  // Neither: the environment decides, with the program's default enclave.
  s = securityFromCommandLine("", "", "/operator");
  EXPECT_FALSE(s.enable);
  EXPECT_EQ(s.enclave, "/operator");
}

TEST(EnclaveFiles, HaveSros2sNames) {
  const auto f = enclaveFiles("ks", "/robot");
  EXPECT_EQ(f.directory, "ks/enclaves/robot");
  EXPECT_EQ(f.identity_ca, "ks/enclaves/robot/identity_ca.cert.pem");
  EXPECT_EQ(f.certificate, "ks/enclaves/robot/cert.pem");
  EXPECT_EQ(f.private_key, "ks/enclaves/robot/key.pem");
  EXPECT_EQ(f.permissions_ca, "ks/enclaves/robot/permissions_ca.cert.pem");
  EXPECT_EQ(f.governance, "ks/enclaves/robot/governance.p7s");
  EXPECT_EQ(f.permissions, "ks/enclaves/robot/permissions.p7s");
}

TEST(SecurityPlugins, AreFoundNextToLibddsc) {
  const std::string dir = securityPluginDirectory();
  EXPECT_FALSE(dir.empty());
}

}  // namespace
}  // namespace quadmpc::dds
