#include "keystore.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_paths.hpp"

namespace quadmpc::test {

int runShell(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::string text;
  std::array<char, 4096> buffer;
  while (const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe))
    text.append(buffer.data(), n);
  const int status = pclose(pipe);
  if (output != nullptr) *output = text;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string keysTool() {
  return source_path("tools/keys/quadmpc-keys");
}

ScratchKeystore::ScratchKeystore(const std::string& create_options) {
  std::string pattern = (std::filesystem::temp_directory_path() / "quadmpc-keys-XXXXXX").string();
  scratch_ = mkdtemp(pattern.data());
  root_ = scratch_ + "/keystore";
  std::string out;
  const int rc = runShell(keysTool() + " create " + root_ + " " + create_options, &out);
  EXPECT_EQ(rc, 0) << out;
}

ScratchKeystore::~ScratchKeystore() {
  std::error_code ec;
  std::filesystem::remove_all(scratch_, ec);
}

void ScratchKeystore::addEnclave(const std::string& name, const std::string& role,
                                 const std::string& options) const {
  std::string out;
  const int rc = runShell(
      keysTool() + " enclave " + root_ + " " + name + " --role " + role + " " + options, &out);
  ASSERT_EQ(rc, 0) << out;
}

std::string ScratchKeystore::enclaveDir(const std::string& name) const {
  return root_ + "/enclaves/" + (name.front() == '/' ? name.substr(1) : name);
}

void ScratchKeystore::sign(const std::string& xml_path, const std::string& p7s_path) const {
  std::string out;
  const int rc = runShell("openssl smime -sign -text -in " + xml_path + " -out " + p7s_path +
                              " -signer " + root_ + "/public/permissions_ca.cert.pem -inkey " +
                              root_ + "/private/permissions_ca.key.pem",
                          &out);
  ASSERT_EQ(rc, 0) << out;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeText(const std::string& path, const std::string& text) {
  // Replace, never write through: the enclave's shared files are symlinks into the keystore.
  std::filesystem::remove(path);
  std::ofstream(path) << text;
}

std::string utcFromNow(long offset_s) {
  const std::time_t t = std::time(nullptr) + offset_s;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  return text;
}

}  // namespace quadmpc::test
