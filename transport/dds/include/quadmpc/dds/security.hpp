#pragma once
// DDS Security for a participant: which enclave of an SROS2-layout keystore it takes, where that
// choice came from (a config file or ROS 2's ROS_SECURITY_* variables), and the files of the
// enclave. Fail closed: security asked for but unusable is an error, never an open participant.
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace quadmpc::dds {

struct SecuritySettings {
  bool enable = false;
  // true (ROS 2's ROS_SECURITY_STRATEGY=Enforce): a missing enclave is an error. false
  // (Permissive): a missing enclave runs the participant without security, with a warning.
  // Files that exist but are invalid are an error either way.
  bool enforce = true;
  std::string keystore;  // the keystore's root directory
  std::string enclave;   // "/robot"; its files are in <keystore>/enclaves/robot
  std::string source;    // where these came from, for messages ("ROS_SECURITY_* variables")
};

// ROS 2's variables: ROS_SECURITY_ENABLE=true enables, ROS_SECURITY_STRATEGY=Enforce enforces,
// ROS_SECURITY_KEYSTORE is the keystore, ROS_SECURITY_ENCLAVE_OVERRIDE replaces the program's
// `default_enclave`. Unset or not "true": security off, as in ROS 2.
SecuritySettings securityFromEnvironment(const std::string& default_enclave);

// A command-line tool's choice: --keystore and --enclave when given (then enforced, as asking
// for security by hand should never run open), else the ROS 2 variables with `default_enclave`.
// An --enclave alone picks the enclave of the keystore in ROS_SECURITY_KEYSTORE.
SecuritySettings securityFromCommandLine(const std::string& keystore, const std::string& enclave,
                                         const std::string& default_enclave);

// The files DDS Security reads, with the names SROS2 gives them.
struct EnclaveFiles {
  std::string directory;
  std::string identity_ca;     // identity_ca.cert.pem
  std::string certificate;     // cert.pem
  std::string private_key;     // key.pem
  std::string permissions_ca;  // permissions_ca.cert.pem
  std::string governance;      // governance.p7s
  std::string permissions;     // permissions.p7s
};

// "/robot" and "robot" both name <keystore>/enclaves/robot.
EnclaveFiles enclaveFiles(const std::string& keystore, const std::string& enclave);

class SecurityError : public std::runtime_error {
 public:
  explicit SecurityError(std::vector<std::string> reasons);
  const std::vector<std::string>& reasons() const noexcept { return reasons_; }

 private:
  std::vector<std::string> reasons_;
};

// What a participant must be created with: `secure` false for an open participant.
struct SecurityPlan {
  bool secure = false;
  EnclaveFiles files;
  // The domain ids the governance's first rule covers, when it gives a range: a participant
  // outside it is refused with that reason rather than Cyclone's generic one.
  std::optional<std::pair<int, int>> governed_domains;
};

// Checks the enclave (checkEnclave) and decides. Throws SecurityError with one line per problem
// when security is enabled and cannot be had; warns and returns an open plan only when not
// enforcing and the enclave does not exist.
SecurityPlan planSecurity(const SecuritySettings& settings);

// Every problem that would make DDS Security refuse the enclave or leave it half-protected, one
// line each, naming the file and the fix: a missing keystore, enclave or file; a certificate or
// key that does not parse, is expired or not yet valid, is not issued by the identity CA, or does
// not match its key; governance or permissions whose signature does not verify with the
// permissions CA, whose XML is malformed, whose validity has passed, or whose subject is not the
// certificate's. `now` is seconds since the Unix epoch (UTC).
// `governance_xml`, when given, receives the verified governance document.
std::vector<std::string> checkEnclave(const SecuritySettings& settings, long long now,
                                      std::string* governance_xml = nullptr);

// The directory holding Cyclone's libdds_security_{auth,ac,crypto}.so: $QUADMPC_DDS_SECURITY_DIR
// when set, else next to libddsc or in its Debian subdirectory. Throws SecurityError if absent.
std::string securityPluginDirectory();

}  // namespace quadmpc::dds
