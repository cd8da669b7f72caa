#include <quadmpc/dds/participant.hpp>
#include <quadmpc/dds/qos.hpp>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <charconv>
#include <cstdlib>
#include <cstring>

namespace quadmpc::dds {

namespace {
void warn_once_without_config() {
  static bool warned = false;
  if (warned || std::getenv("CYCLONEDDS_URI") != nullptr) return;
  warned = true;
  spdlog::warn(
      "CYCLONEDDS_URI is not set; Cyclone DDS uses its defaults (multicast on the first "
      "interface). Point it at config/dds/loopback.xml or a robot network config.");
}

// The participant QoS properties through which Cyclone loads and configures its three DDS
// Security plugins (the same ones rmw_cyclonedds_cpp sets for SROS2).
Qos securityQos(const EnclaveFiles& f) {
  Qos qos;
  const std::string dir = securityPluginDirectory();
  const auto plugin = [&](const char* kind, const char* library, const char* name) {
    dds_qset_prop(qos.raw(), fmt::format("dds.sec.{}.library.path", kind).c_str(),
                  fmt::format("{}/libdds_security_{}.so", dir, library).c_str());
    dds_qset_prop(qos.raw(), fmt::format("dds.sec.{}.library.init", kind).c_str(),
                  fmt::format("init_{}", name).c_str());
    dds_qset_prop(qos.raw(), fmt::format("dds.sec.{}.library.finalize", kind).c_str(),
                  fmt::format("finalize_{}", name).c_str());
  };
  plugin("auth", "auth", "authentication");
  plugin("access", "ac", "access_control");
  plugin("crypto", "crypto", "crypto");
  const auto file = [&](const char* name, const std::string& path) {
    dds_qset_prop(qos.raw(), name, ("file:" + path).c_str());
  };
  file("dds.sec.auth.identity_ca", f.identity_ca);
  file("dds.sec.auth.identity_certificate", f.certificate);
  file("dds.sec.auth.private_key", f.private_key);
  file("dds.sec.access.permissions_ca", f.permissions_ca);
  file("dds.sec.access.governance", f.governance);
  file("dds.sec.access.permissions", f.permissions);
  return qos;
}

dds_entity_t createSecure(dds_domainid_t domain, const SecurityPlan& security) {
  warn_once_without_config();
  if (!security.secure) return dds_create_participant(domain, nullptr, nullptr);
  if (const auto& range = security.governed_domains;
      range &&
      (static_cast<int>(domain) < range->first || static_cast<int>(domain) > range->second))
    throw SecurityError({fmt::format(
        "DDS domain {} is outside the domains {}..{} that {} governs (choose ROS_DOMAIN_ID or "
        "--domain within them, or make the keystore with quadmpc-keys create --domains; Cyclone's "
        "access control takes ids up to 230)",
        domain, range->first, range->second, security.files.governance)});
  const Qos qos = securityQos(security.files);
  const dds_entity_t handle = dds_create_participant(domain, qos.get(), nullptr);
  if (handle < 0)
    throw SecurityError({fmt::format(
        "{}: DDS Security refused this enclave ({}); Cyclone's log above says which file",
        security.files.directory, dds_strretcode(handle))});
  return handle;
}
}  // namespace

Participant::Participant(dds_domainid_t domain)
    : entity_((warn_once_without_config(), dds_create_participant(domain, nullptr, nullptr)),
              "create participant"),
      domain_(domain) {}

Participant::Participant(dds_domainid_t domain, const SecurityPlan& security)
    : entity_(createSecure(domain, security), "create participant"),
      domain_(domain),
      secure_(security.secure) {}

dds_domainid_t ros_domain_id_from_environment() {
  const char* text = std::getenv("ROS_DOMAIN_ID");
  if (text == nullptr) return 0;
  unsigned value = 0;
  const char* end = text + std::strlen(text);
  const auto [ptr, ec] = std::from_chars(text, end, value);
  // ROS 2 accepts 0..232 on Linux (ports must stay below 65535).
  if (ec != std::errc() || ptr != end || value > 232) return 0;
  return static_cast<dds_domainid_t>(value);
}

}  // namespace quadmpc::dds
