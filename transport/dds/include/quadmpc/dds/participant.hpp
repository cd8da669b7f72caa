#pragma once
// A domain participant: the root every topic, reader, writer and waitset hangs off.
#include <quadmpc/dds/entity.hpp>
#include <quadmpc/dds/security.hpp>

#include <cstdint>
#include <optional>

namespace quadmpc::dds {

class Participant {
 public:
  // domain: a DDS domain id; ROS 2 uses ROS_DOMAIN_ID (default 0) for the same number.
  explicit Participant(dds_domainid_t domain = 0);
  // With DDS Security when `security.secure`: authenticated with the enclave's certificate,
  // bound by its permissions and the governance. Throws SecurityError when Cyclone refuses it.
  Participant(dds_domainid_t domain, const SecurityPlan& security);
  dds_entity_t handle() const noexcept { return entity_.handle(); }
  dds_domainid_t domain() const noexcept { return domain_; }
  bool secure() const noexcept { return secure_; }

 private:
  Entity entity_;
  dds_domainid_t domain_;
  bool secure_ = false;
};

// The domain id ROS 2 tools would use: ROS_DOMAIN_ID when set to a valid number, else 0.
dds_domainid_t ros_domain_id_from_environment();

}  // namespace quadmpc::dds
