#pragma once
// Keystores for the security tests, made by the real tools/keys/quadmpc-keys in a scratch
// directory, plus the shell steps that spoil them the ways real deployments go wrong.
#include <string>
#include <vector>

namespace quadmpc::test {

// Runs `command` with /bin/sh; returns its exit status and, in `output`, stdout and stderr.
int runShell(const std::string& command, std::string* output = nullptr);

class ScratchKeystore {
 public:
  // A fresh keystore under a new temporary directory (removed on destruction); `create_options`
  // are passed to `quadmpc-keys create`.
  explicit ScratchKeystore(const std::string& create_options = "");
  ~ScratchKeystore();
  ScratchKeystore(const ScratchKeystore&) = delete;
  ScratchKeystore& operator=(const ScratchKeystore&) = delete;

  // quadmpc-keys enclave ROOT NAME --role ROLE OPTIONS; fails the test when it fails.
  void addEnclave(const std::string& name, const std::string& role,
                  const std::string& options = "") const;
  const std::string& root() const { return root_; }
  std::string enclaveDir(const std::string& name) const;
  // Re-signs `xml_path` with this keystore's permissions CA into `p7s_path`.
  void sign(const std::string& xml_path, const std::string& p7s_path) const;

 private:
  std::string scratch_, root_;
};

std::string keysTool();  // the path of tools/keys/quadmpc-keys
std::string readText(const std::string& path);
void writeText(const std::string& path, const std::string& text);
// UTC "YYYY-MM-DDTHH:MM:SS" at now + offset_s.
std::string utcFromNow(long offset_s);

}  // namespace quadmpc::test
