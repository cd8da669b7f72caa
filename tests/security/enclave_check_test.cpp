// checkEnclave against keystores made by quadmpc-keys and then broken the ways deployments
// break them: each problem must be reported, in one line naming the file.
#include <gtest/gtest.h>

#include <quadmpc/dds/participant.hpp>
#include <quadmpc/dds/security.hpp>

#include <ctime>
#include <filesystem>

#include "support/keystore.hpp"

namespace quadmpc::test {
namespace {

namespace fs = std::filesystem;

dds::SecuritySettings settingsFor(const ScratchKeystore& ks, const std::string& enclave) {
  dds::SecuritySettings s;
  s.enable = true;
  s.keystore = ks.root();
  s.enclave = enclave;
  s.source = "test";
  return s;
}

std::vector<std::string> problemsOf(const ScratchKeystore& ks, const std::string& enclave) {
  return dds::checkEnclave(settingsFor(ks, enclave), std::time(nullptr));
}

// Exactly one problem, mentioning every one of `parts`.
void expectOneProblem(const std::vector<std::string>& problems,
                      const std::vector<std::string>& parts) {
  ASSERT_EQ(problems.size(), 1u) << ::testing::PrintToString(problems);
  for (const auto& part : parts)
    EXPECT_NE(problems[0].find(part), std::string::npos) << problems[0] << "\nlacks: " << part;
  EXPECT_EQ(problems[0].find('\n'), std::string::npos) << "one line: " << problems[0];
}

TEST(EnclaveCheck, AFreshEnclaveOfEveryRoleHasNoProblem) {
  ScratchKeystore ks;
  for (const char* role : {"robot", "operator", "observer", "estop"}) {
    ks.addEnclave(std::string("/") + role, role);
    EXPECT_TRUE(problemsOf(ks, std::string("/") + role).empty())
        << role << ": " << ::testing::PrintToString(problemsOf(ks, std::string("/") + role));
  }
  // SROS2 names enclaves with nested paths too.
  ks.addEnclave("/team/laptop", "operator");
  EXPECT_TRUE(problemsOf(ks, "/team/laptop").empty());
  EXPECT_TRUE(problemsOf(ks, "team/laptop").empty()) << "the leading slash is optional";
}

TEST(EnclaveCheck, AMissingKeystoreNamesTheCommandThatCreatesIt) {
  dds::SecuritySettings s;
  s.enable = true;
  s.keystore = "/nonexistent/quadmpc-keys";
  s.enclave = "/robot";
  expectOneProblem(dds::checkEnclave(s, std::time(nullptr)),
                   {"/nonexistent/quadmpc-keys", "does not exist", "quadmpc-keys create"});
}

TEST(EnclaveCheck, AMissingEnclaveNamesTheCommandThatAddsIt) {
  ScratchKeystore ks;
  expectOneProblem(problemsOf(ks, "/robot"), {"/robot", "not in keystore", "quadmpc-keys enclave"});
}

TEST(EnclaveCheck, AMissingFileIsNamed) {
  ScratchKeystore ks;
  ks.addEnclave("/robot", "robot");
  fs::remove(ks.enclaveDir("/robot") + "/key.pem");
  expectOneProblem(problemsOf(ks, "/robot"), {"key.pem", "missing"});
}

TEST(EnclaveCheck, MalformedPermissionsXmlIsReportedWithItsLine) {
  ScratchKeystore ks;
  ks.addEnclave("/robot", "robot");
  const std::string dir = ks.enclaveDir("/robot");
  std::string xml = readText(dir + "/permissions.xml");
  const auto at = xml.find("</subject_name>");
  ASSERT_NE(at, std::string::npos);
  xml.erase(at, std::string("</subject_name>").size());  // an unclosed element
  writeText(dir + "/permissions.xml", xml);
  ks.sign(dir + "/permissions.xml", dir + "/permissions.p7s");  // properly signed, still broken
  expectOneProblem(problemsOf(ks, "/robot"), {"permissions.p7s", "malformed XML", "line"});
}

TEST(EnclaveCheck, MalformedGovernanceIsReported) {
  ScratchKeystore ks;
  ks.addEnclave("/robot", "robot");
  const std::string governance = ks.root() + "/enclaves/governance.xml";
  std::string xml = readText(governance);
  xml.replace(xml.find("</topic_access_rules>"), 21, "</topic_rules>");
  writeText(governance, xml);
  ks.sign(governance, ks.root() + "/enclaves/governance.p7s");
  expectOneProblem(problemsOf(ks, "/robot"), {"governance.p7s", "malformed XML", "topic_rules"});
}

TEST(EnclaveCheck, PermissionsEditedAfterSigningFailTheirSignature) {
  ScratchKeystore ks;
  ks.addEnclave("/observer", "observer");
  const std::string p7s = ks.enclaveDir("/observer") + "/permissions.p7s";
  std::string text = readText(p7s);
  // An observer granting itself the command topics, without the CA's key.
  const auto at = text.find("<topic>rt/*</topic>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 19, "<topic>rt/cmd_vel</topic>");
  writeText(p7s, text);
  expectOneProblem(problemsOf(ks, "/observer"), {"permissions.p7s", "does not verify"});
}

TEST(EnclaveCheck, ACertificateFromAnotherKeystoreIsNotIssuedByThisCa) {
  ScratchKeystore ks, other;
  ks.addEnclave("/robot", "robot");
  other.addEnclave("/robot", "robot");
  for (const char* f : {"/cert.pem", "/key.pem"})
    fs::copy_file(other.enclaveDir("/robot") + f, ks.enclaveDir("/robot") + f,
                  fs::copy_options::overwrite_existing);
  expectOneProblem(problemsOf(ks, "/robot"), {"cert.pem", "not issued by", "identity CA"});
}

TEST(EnclaveCheck, ACertificateForAnotherEnclaveDoesNotMatchThePermissions) {
  ScratchKeystore ks;
  ks.addEnclave("/robot", "robot");
  ks.addEnclave("/operator", "operator");
  for (const char* f : {"/cert.pem", "/key.pem"})
    fs::copy_file(ks.enclaveDir("/operator") + f, ks.enclaveDir("/robot") + f,
                  fs::copy_options::overwrite_existing);
  expectOneProblem(problemsOf(ks, "/robot"),
                   {"permissions.p7s", "CN=/robot", "CN=/operator", "another enclave"});
}

TEST(EnclaveCheck, AKeyOfAnotherEnclaveDoesNotBelongToTheCertificate) {
  ScratchKeystore ks;
  ks.addEnclave("/robot", "robot");
  ks.addEnclave("/operator", "operator");
  fs::copy_file(ks.enclaveDir("/operator") + "/key.pem", ks.enclaveDir("/robot") + "/key.pem",
                fs::copy_options::overwrite_existing);
  expectOneProblem(problemsOf(ks, "/robot"), {"key.pem", "does not belong to", "cert.pem"});
}

TEST(EnclaveCheck, ExpiredAndFuturePermissionsAreRefused) {
  ScratchKeystore ks;
  ks.addEnclave("/old", "operator",
                "--not-before " + utcFromNow(-7200) + " --not-after " + utcFromNow(-3600));
  expectOneProblem(problemsOf(ks, "/old"), {"permissions.p7s", "expired", "--days"});
  ks.addEnclave("/later", "operator",
                "--not-before " + utcFromNow(3600) + " --not-after " + utcFromNow(7200));
  expectOneProblem(problemsOf(ks, "/later"), {"permissions.p7s", "not valid before"});
  // The same check at a time inside the window finds nothing.
  EXPECT_TRUE(dds::checkEnclave(settingsFor(ks, "/later"), std::time(nullptr) + 5400).empty());
}

TEST(EnclaveCheck, AnExpiredCertificateIsRefused) {
  ScratchKeystore ks;
  ks.addEnclave("/robot", "robot", "--days 2");
  // Three days on, the certificate (2 days) has expired; the permissions (2 days) too.
  const auto problems =
      dds::checkEnclave(settingsFor(ks, "/robot"), std::time(nullptr) + 3 * 86400);
  ASSERT_EQ(problems.size(), 2u) << ::testing::PrintToString(problems);
  EXPECT_NE(problems[0].find("cert.pem: the identity certificate expired"), std::string::npos)
      << problems[0];
}

TEST(PlanSecurity, EnforcedRefusesAndPermissiveRunsOpenOnlyWithoutAnEnclave) {
  ScratchKeystore ks;
  auto s = settingsFor(ks, "/robot");
  s.enforce = true;
  EXPECT_THROW(dds::planSecurity(s), dds::SecurityError);
  s.enforce = false;  // ROS 2's Permissive: no enclave, no security (with a warning)
  EXPECT_FALSE(dds::planSecurity(s).secure);
  ks.addEnclave("/robot", "robot");
  EXPECT_TRUE(dds::planSecurity(s).secure);
  // An enclave that exists but is broken is refused even when permissive.
  fs::remove(ks.enclaveDir("/robot") + "/cert.pem");
  EXPECT_THROW(dds::planSecurity(s), dds::SecurityError);
  s.enable = false;
  EXPECT_FALSE(dds::planSecurity(s).secure);
}

TEST(SecureParticipant, ADomainOutsideTheGovernanceIsRefusedWithTheReason) {
  ScratchKeystore ks("--domains 10-20");
  ks.addEnclave("/robot", "robot");
  const auto plan = dds::planSecurity(settingsFor(ks, "/robot"));
  ASSERT_TRUE(plan.governed_domains.has_value());
  EXPECT_EQ(*plan.governed_domains, (std::pair{10, 20}));
  try {
    dds::Participant outside(21, plan);
    FAIL() << "a participant on domain 21 was created";
  } catch (const dds::SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("domain 21 is outside the domains 10..20"),
              std::string::npos)
        << e.what();
  }
  const dds::Participant inside(15, plan);
  EXPECT_TRUE(inside.secure());
}

}  // namespace
}  // namespace quadmpc::test
