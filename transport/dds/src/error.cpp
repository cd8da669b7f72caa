#include <quadmpc/dds/error.hpp>

#include <string>

namespace quadmpc::dds {

namespace {
std::string describe(std::string_view what, dds_return_t code) {
  std::string text(what);
  text += ": ";
  text += dds_strretcode(code);
  if (code == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY)
    text += " (this enclave's permissions do not grant it: see quadmpc-keys show)";
  return text;
}
}  // namespace

DdsError::DdsError(std::string_view what, dds_return_t code)
    : std::runtime_error(describe(what, code)), code_(code) {}

dds_return_t check(dds_return_t rc, std::string_view what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

std::string Failure::message() const {
  return describe(what, code);
}

}  // namespace quadmpc::dds
