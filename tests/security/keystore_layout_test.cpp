// What quadmpc-keys writes, against SROS2's keystore layout as ROS 2 documents it
// (`ros2 security create_keystore` / `create_enclave`), written out here:
//
//   KEYSTORE/public/{identity_ca,permissions_ca}.cert.pem
//   KEYSTORE/private/{identity_ca,permissions_ca}.key.pem
//   KEYSTORE/enclaves/governance.{xml,p7s}
//   KEYSTORE/enclaves/<enclave path>/{cert.pem, key.pem, identity_ca.cert.pem,
//       permissions_ca.cert.pem, governance.p7s, permissions.xml, permissions.p7s}
//
// SROS2 by default makes both CAs links to one public/ca.cert.pem; quadmpc-keys makes two
// separate authorities, which the layout allows. The test also checks, with the openssl command
// line (an implementation independent of the daemon's checks), that what is signed verifies.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <ctime>
#include <filesystem>

#include "support/keystore.hpp"

namespace quadmpc::test {
namespace {

namespace fs = std::filesystem;

std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const auto a = text.find(open);
  if (a == std::string::npos) return {};
  const auto b = text.find(close, a);
  return text.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

// The protection kinds of the governance rule for `topic_expression`.
std::string ruleFor(const std::string& governance, const std::string& expression) {
  const auto at = governance.find("<topic_expression>" + expression + "</topic_expression>");
  if (at == std::string::npos) return {};
  return governance.substr(at, governance.find("</topic_rule>", at) - at);
}

class KeystoreLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    keystore_ = new ScratchKeystore();
    for (const char* role : {"robot", "operator", "observer", "estop"})
      keystore_->addEnclave(std::string("/") + role, role, "--days 30");
  }
  static void TearDownTestSuite() { delete keystore_; }
  static std::string permissionsOf(const char* enclave) {
    return readText(keystore_->enclaveDir(enclave) + "/permissions.xml");
  }
  static ScratchKeystore* keystore_;
};
ScratchKeystore* KeystoreLayout::keystore_ = nullptr;

TEST_F(KeystoreLayout, HasSros2sDirectoriesAndFileNames) {
  const std::string root = keystore_->root();
  for (const char* f : {"public/identity_ca.cert.pem", "public/permissions_ca.cert.pem",
                        "private/identity_ca.key.pem", "private/permissions_ca.key.pem",
                        "enclaves/governance.xml", "enclaves/governance.p7s"})
    EXPECT_TRUE(fs::is_regular_file(root + "/" + f)) << f;
  for (const char* enclave : {"/robot", "/operator", "/observer", "/estop"}) {
    const std::string dir = keystore_->enclaveDir(enclave);
    for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem",
                          "governance.p7s", "permissions.xml", "permissions.p7s"})
      EXPECT_TRUE(fs::exists(dir + "/" + f)) << enclave << "/" << f;
    // The shared files are relative links into the keystore, so it can be moved as a whole.
    for (const auto& [link, target] :
         {std::pair{"identity_ca.cert.pem", "public/identity_ca.cert.pem"},
          std::pair{"permissions_ca.cert.pem", "public/permissions_ca.cert.pem"},
          std::pair{"governance.p7s", "enclaves/governance.p7s"}}) {
      const fs::path p = dir + "/" + link;
      ASSERT_TRUE(fs::is_symlink(p)) << p;
      EXPECT_TRUE(fs::read_symlink(p).is_relative()) << p;
      EXPECT_EQ(fs::canonical(p), fs::canonical(root + "/" + target)) << p;
    }
  }
}

TEST_F(KeystoreLayout, PrivateKeysAreReadableByTheOwnerOnly) {
  struct stat st {};
  ASSERT_EQ(stat((keystore_->root() + "/private").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  for (const std::string& key : {keystore_->root() + "/private/identity_ca.key.pem",
                                 keystore_->enclaveDir("/robot") + "/key.pem"}) {
    ASSERT_EQ(stat(key.c_str(), &st), 0) << key;
    EXPECT_EQ(st.st_mode & 0077, 0u) << key;
  }
}

TEST_F(KeystoreLayout, CertificatesAndSignaturesVerifyWithOpenssl) {
  const std::string root = keystore_->root(), dir = keystore_->enclaveDir("/operator");
  std::string out;
  EXPECT_EQ(runShell("openssl verify -CAfile " + root + "/public/identity_ca.cert.pem " + dir +
                         "/cert.pem",
                     &out),
            0)
      << out;
  // Two separate authorities: the identity CA does not verify a permissions signature.
  EXPECT_NE(runShell("openssl verify -CAfile " + root + "/public/permissions_ca.cert.pem " + dir +
                         "/cert.pem",
                     &out),
            0);
  for (const std::string& p7s : {dir + "/permissions.p7s", root + "/enclaves/governance.p7s"})
    EXPECT_EQ(runShell("openssl smime -verify -text -in " + p7s + " -CAfile " + root +
                           "/public/permissions_ca.cert.pem -out /dev/null",
                       &out),
              0)
        << p7s << ": " << out;
  ASSERT_EQ(
      runShell("openssl x509 -noout -subject -nameopt RFC2253 -in " + dir + "/cert.pem", &out), 0);
  EXPECT_NE(out.find("CN=/operator"), std::string::npos) << out;
}

TEST_F(KeystoreLayout, GovernanceEncryptsCommandsSignsTelemetryAndRefusesStrangers) {
  const std::string g = readText(keystore_->root() + "/enclaves/governance.xml");
  EXPECT_NE(g.find("<allow_unauthenticated_participants>false<"), std::string::npos);
  EXPECT_NE(g.find("<enable_join_access_control>true<"), std::string::npos);
  EXPECT_NE(g.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
  for (const char* topic : {"rt/cmd_vel", "rt/quadmpc/gait_cmd", "rt/quadmpc/estop"}) {
    const std::string rule = ruleFor(g, topic);
    ASSERT_FALSE(rule.empty()) << topic;
    EXPECT_NE(rule.find("<data_protection_kind>ENCRYPT<"), std::string::npos) << topic;
    EXPECT_NE(rule.find("<metadata_protection_kind>ENCRYPT<"), std::string::npos) << topic;
    EXPECT_NE(rule.find("<enable_write_access_control>true<"), std::string::npos) << topic;
    // Matched in order: a command rule must come before the catch-all.
    EXPECT_LT(g.find(rule), g.find("<topic_expression>*<")) << topic;
  }
  const std::string rest = ruleFor(g, "*");
  EXPECT_NE(rest.find("<data_protection_kind>SIGN<"), std::string::npos) << rest;

  ScratchKeystore encrypted("--encrypt-telemetry");
  const std::string e = readText(encrypted.root() + "/enclaves/governance.xml");
  EXPECT_NE(ruleFor(e, "*").find("<data_protection_kind>ENCRYPT<"), std::string::npos);
}

TEST_F(KeystoreLayout, EachRoleIsGrantedWhatItNeedsAndNothingElse) {
  const auto publishes = [](const std::string& xml, const std::string& topic) {
    return between(xml, "<publish>", "</publish>").find("<topic>" + topic + "</topic>") !=
           std::string::npos;
  };
  const auto subscribes = [](const std::string& xml, const std::string& topic) {
    return between(xml, "<subscribe>", "</subscribe>").find("<topic>" + topic + "</topic>") !=
           std::string::npos;
  };
  const std::string robot = permissionsOf("/robot"), op = permissionsOf("/operator"),
                    observer = permissionsOf("/observer"), estop = permissionsOf("/estop");
  for (const char* t : {"rt/cmd_vel", "rt/quadmpc/gait_cmd", "rt/quadmpc/estop"}) {
    EXPECT_TRUE(publishes(op, t)) << t;
    EXPECT_FALSE(publishes(robot, t)) << t;
    EXPECT_FALSE(publishes(observer, t)) << t;
    EXPECT_FALSE(publishes(robot, "rt/*")) << "a wildcard would grant " << t;
  }
  EXPECT_TRUE(publishes(estop, "rt/quadmpc/estop"));
  EXPECT_FALSE(publishes(estop, "rt/cmd_vel"));
  EXPECT_FALSE(publishes(estop, "rt/quadmpc/gait_cmd"));
  for (const char* t : {"rt/joint_states", "rt/odom", "rt/imu", "rt/quadmpc/status"})
    EXPECT_TRUE(publishes(robot, t)) << t;
  EXPECT_TRUE(subscribes(robot, "rt/*"));
  EXPECT_TRUE(subscribes(observer, "rt/*"));
  EXPECT_TRUE(subscribes(estop, "rt/quadmpc/status"));
  for (const std::string* p : {&robot, &op, &observer, &estop}) {
    EXPECT_NE(p->find("<default>DENY</default>"), std::string::npos);
  }
  EXPECT_NE(robot.find("<subject_name>CN=/robot</subject_name>"), std::string::npos);
}

TEST_F(KeystoreLayout, PermissionsAreValidForTheDaysAsked) {
  const std::string p = permissionsOf("/robot");
  const std::string after = between(p, "<not_after>", "</not_after>").substr(11);
  // --days 30: within a minute of 30 days from now.
  std::tm tm{};
  ASSERT_NE(strptime(after.c_str(), "%Y-%m-%dT%H:%M:%S", &tm), nullptr) << after;
  const double days = (timegm(&tm) - std::time(nullptr)) / 86400.0;
  EXPECT_NEAR(days, 30.0, 1.0 / 1440);
}

TEST(QuadmpcKeys, RefusesBadArgumentsWithAOneLineReason) {
  ScratchKeystore ks;
  std::string out;
  EXPECT_EQ(runShell(keysTool() + " enclave " + ks.root() + " /x --role admin", &out), 1);
  EXPECT_NE(out.find("'admin' is not one of robot, operator, observer, estop"), std::string::npos)
      << out;
  EXPECT_EQ(runShell(keysTool() + " enclave /nonexistent/ks /x --role robot", &out), 1);
  EXPECT_NE(out.find("quadmpc-keys create /nonexistent/ks"), std::string::npos) << out;
  EXPECT_EQ(runShell(keysTool() + " create " + ks.root(), &out), 1) << "never overwrites";
  EXPECT_EQ(runShell(keysTool() + " enclave " + ks.root() + " /x --role robot --days 0", &out), 1);
  EXPECT_EQ(runShell(keysTool() + " enclave " + ks.root() + " 'a b' --role robot", &out), 1);
}

}  // namespace
}  // namespace quadmpc::test
