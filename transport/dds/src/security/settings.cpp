// Where a participant's security settings come from, and the fail-closed decision on them.
#include <dds/dds.h>
#include <dlfcn.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <quadmpc/dds/security.hpp>

#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "xml_scan.hpp"

namespace quadmpc::dds {
namespace {

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value != nullptr ? value : "";
}

std::string joinLines(const std::vector<std::string>& lines) {
  std::string all;
  for (const auto& line : lines) all += (all.empty() ? "" : "\n") + line;
  return all;
}

}  // namespace

SecurityError::SecurityError(std::vector<std::string> reasons)
    : std::runtime_error(joinLines(reasons)), reasons_(std::move(reasons)) {}

SecuritySettings securityFromEnvironment(const std::string& default_enclave) {
  SecuritySettings s;
  s.source = "ROS_SECURITY_* variables";
  // ROS 2 compares these exactly: only "true" enables, only "Enforce" enforces.
  s.enable = environment("ROS_SECURITY_ENABLE") == "true";
  s.enforce = environment("ROS_SECURITY_STRATEGY") == "Enforce";
  s.keystore = environment("ROS_SECURITY_KEYSTORE");
  const std::string override_enclave = environment("ROS_SECURITY_ENCLAVE_OVERRIDE");
  s.enclave = override_enclave.empty() ? default_enclave : override_enclave;
  return s;
}

SecuritySettings securityFromCommandLine(const std::string& keystore, const std::string& enclave,
                                         const std::string& default_enclave) {
  SecuritySettings s = securityFromEnvironment(default_enclave);
  if (!enclave.empty()) s.enclave = enclave;  // the option wins over ROS_SECURITY_ENCLAVE_OVERRIDE
  if (keystore.empty() && enclave.empty()) return s;
  s.source = "--keystore/--enclave";
  s.enable = true;
  s.enforce = true;
  if (!keystore.empty()) s.keystore = keystore;
  return s;
}

EnclaveFiles enclaveFiles(const std::string& keystore, const std::string& enclave) {
  std::string relative = enclave;
  while (!relative.empty() && relative.front() == '/') relative.erase(0, 1);
  EnclaveFiles f;
  f.directory = (std::filesystem::path(keystore) / "enclaves" / relative).string();
  const auto file = [&](const char* name) {
    return (std::filesystem::path(f.directory) / name).string();
  };
  f.identity_ca = file("identity_ca.cert.pem");
  f.certificate = file("cert.pem");
  f.private_key = file("key.pem");
  f.permissions_ca = file("permissions_ca.cert.pem");
  f.governance = file("governance.p7s");
  f.permissions = file("permissions.p7s");
  return f;
}

SecurityPlan planSecurity(const SecuritySettings& settings) {
  SecurityPlan plan;
  if (!settings.enable) return plan;
  const auto files = enclaveFiles(settings.keystore, settings.enclave);
  std::error_code ec;
  if (!settings.enforce && !settings.keystore.empty() &&
      !std::filesystem::is_directory(files.directory, ec)) {
    // ROS 2's Permissive strategy: no enclave, no security. Said loudly, never silently.
    spdlog::warn(
        "DDS Security is enabled but not enforced ({}): enclave {} not found in {}, so this "
        "participant runs WITHOUT security; set ROS_SECURITY_STRATEGY=Enforce (or "
        "security.enforce: "
        "true) to refuse instead",
        settings.source, settings.enclave, settings.keystore);
    return plan;
  }
  std::string governance;
  auto problems = checkEnclave(settings, static_cast<long long>(std::time(nullptr)), &governance);
  if (!problems.empty()) throw SecurityError(std::move(problems));
  plan.secure = true;
  plan.files = files;
  const auto min = security::xmlElementText(governance, "min");
  const auto max = security::xmlElementText(governance, "max");
  if (min && max) {
    try {
      plan.governed_domains = std::pair{std::stoi(*min), std::stoi(*max)};
    } catch (const std::exception&) {
      // Not numbers: Cyclone will say so.
    }
  }
  return plan;
}

std::string securityPluginDirectory() {
  namespace fs = std::filesystem;
  const auto has_plugins = [](const fs::path& dir) {
    std::error_code ec;
    return fs::exists(dir / "libdds_security_auth.so", ec) &&
           fs::exists(dir / "libdds_security_ac.so", ec) &&
           fs::exists(dir / "libdds_security_crypto.so", ec);
  };
  if (const auto dir = environment("QUADMPC_DDS_SECURITY_DIR"); !dir.empty()) {
    if (has_plugins(dir)) return dir;
    throw SecurityError({fmt::format(
        "QUADMPC_DDS_SECURITY_DIR={}: libdds_security_auth.so, _ac.so and _crypto.so are not all "
        "there",
        dir)});
  }
  // Debian installs the plugins in a subdirectory of libddsc's, off the loader's search path,
  // so they are found from where libddsc itself was loaded.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) != 0 &&
      info.dli_fname != nullptr) {
    const fs::path lib_dir = fs::path(info.dli_fname).parent_path();
    for (const auto& dir : {lib_dir / "libddsc0debian", lib_dir}) {
      if (has_plugins(dir)) return dir.string();
    }
  }
  throw SecurityError(
      {"the DDS Security plugins (libdds_security_auth.so, _ac.so, _crypto.so) are not installed "
       "next to libddsc (apt-get install libddsc0debian, or set QUADMPC_DDS_SECURITY_DIR)"});
}

}  // namespace quadmpc::dds
