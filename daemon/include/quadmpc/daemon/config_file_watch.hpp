#pragma once
// Notices that quadmpcd's config file changed on disk after start-up. The daemon never applies
// a changed file while it drives the robot (gains, limits and the URDF half-swapped mid-stride
// are worse than either); it runs the configuration it validated at start and says, once, that
// the file now differs, so that nobody believes an edit took effect. Polled by the I/O thread.
#include <cstdint>
#include <string>

namespace quadmpc::daemon {

class ConfigFileWatch {
 public:
  // Remembers the file's size, modification time and content hash now.
  explicit ConfigFileWatch(std::string path);

  // A message the first time the file differs from what was read at start (changed, replaced
  // or removed), else empty. Reads the file only when its size or time moved.
  std::string poll();

 private:
  struct Stamp {
    bool exists = false;
    std::int64_t size = 0;
    std::int64_t mtime_ns = 0;
    std::uint64_t hash = 0;
  };
  Stamp stamp(bool hash) const;

  std::string path_;
  Stamp start_;
  Stamp last_;
  bool reported_ = false;
};

}  // namespace quadmpc::daemon
