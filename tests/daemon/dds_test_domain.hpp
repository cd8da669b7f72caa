#pragma once
// A DDS domain for one quadmpcd test process: 231..250 unless asked otherwise, each held with an
// advisory lock on a file for the process's lifetime, so daemons of tests run in parallel never
// hear each other. (DDS Security in Cyclone takes domain ids up to 230 only.)
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace quadmpc::test {

inline int lockFreeDomain(int first = 231, int last = 250) {
  static int held_fd = -1;
  for (int domain = first; domain <= last; ++domain) {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("quadmpc-test-dds-domain-" + std::to_string(domain) + ".lock"))
                                 .string();
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) {
      if (held_fd >= 0) ::close(held_fd);
      held_fd = fd;
      return domain;
    }
    ::close(fd);
  }
  ADD_FAILURE() << "no free DDS test domain in " << first << ".." << last;
  return first;
}

}  // namespace quadmpc::test
