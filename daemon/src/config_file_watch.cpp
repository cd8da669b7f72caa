#include "quadmpc/daemon/config_file_watch.hpp"

#include <sys/stat.h>

#include <fstream>
#include <iterator>

namespace quadmpc::daemon {
namespace {

// FNV-1a: a touch (same bytes, new time) is not a change.
std::uint64_t contentHash(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 14695981039346656037ull;
  for (std::istreambuf_iterator<char> it(in), end; it != end; ++it) {
    h = (h ^ static_cast<unsigned char>(*it)) * 1099511628211ull;
  }
  return h;
}

}  // namespace

ConfigFileWatch::ConfigFileWatch(std::string path) : path_(std::move(path)) {
  start_ = stamp(true);
  last_ = start_;
}

ConfigFileWatch::Stamp ConfigFileWatch::stamp(bool hash) const {
  Stamp s;
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return s;
  s.exists = true;
  s.size = static_cast<std::int64_t>(st.st_size);
  s.mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec;
  if (hash) s.hash = contentHash(path_);
  return s;
}

std::string ConfigFileWatch::poll() {
  if (reported_) return {};
  Stamp now = stamp(false);
  if (now.exists == last_.exists && now.size == last_.size && now.mtime_ns == last_.mtime_ns) {
    return {};
  }
  if (now.exists) now.hash = contentHash(path_);
  last_ = now;
  if (!now.exists && start_.exists) {
    reported_ = true;
    return path_ + " was removed after start-up; quadmpcd runs the configuration it read then";
  }
  if (now.exists && (!start_.exists || now.hash != start_.hash || now.size != start_.size)) {
    reported_ = true;
    return path_ +
           " changed after start-up; quadmpcd runs the configuration it read then: restart it "
           "to apply the file (quadmpcd --check --config " +
           path_ + " first)";
  }
  return {};
}

}  // namespace quadmpc::daemon
