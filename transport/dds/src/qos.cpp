#include <quadmpc/dds/qos.hpp>

#include <utility>

namespace quadmpc::dds {

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::~Qos() {
  if (qos_ != nullptr) dds_delete_qos(qos_);
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(qos_, other.qos_);
  return *this;
}
Qos::Qos(const Qos& other) : qos_(dds_create_qos()) {
  dds_copy_qos(qos_, other.qos_);
}
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) dds_copy_qos(qos_, other.qos_);
  return *this;
}

Qos& Qos::reliable(std::chrono::milliseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(max_blocking.count()));
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::keep_last(std::int32_t depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::volatile_durability() {
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::transient_local() {
  dds_qset_durability(qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  return *this;
}

Qos Qos::command() {
  Qos qos;
  qos.reliable().keep_last(1).volatile_durability();
  return qos;
}
Qos Qos::viewer() {
  return command();  // the same profile, asked for by RViz2 instead of `ros2 topic pub`
}
Qos Qos::latched() {
  Qos qos;
  qos.reliable().keep_last(1).transient_local();
  return qos;
}
Qos Qos::telemetry(std::int32_t depth) {
  Qos qos;
  qos.best_effort().keep_last(depth).volatile_durability();
  return qos;
}

}  // namespace quadmpc::dds
