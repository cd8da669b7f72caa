// ConfigFileWatch: quadmpcd says once that its config file changed on disk, and does not take a
// touch (same bytes, new time) for a change.
#include "quadmpc/daemon/config_file_watch.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

namespace quadmpc::daemon {
namespace {

namespace fs = std::filesystem;

fs::path freshFile(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() /
                     ("quadmpc-watch-" + name + "-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p;
}

// File times can be coarse: step them explicitly so that each edit is visible.
void bumpTime(const fs::path& p, int seconds) {
  fs::last_write_time(p, fs::last_write_time(p) + std::chrono::seconds(seconds));
}

TEST(ConfigFileWatch, AnEditIsReportedOnceATouchIsNot) {
  const fs::path p = freshFile("edit", "solver:\n  iterations: 1\n");
  ConfigFileWatch watch(p.string());
  EXPECT_EQ(watch.poll(), "");
  bumpTime(p, 5);  // touched: the same bytes
  EXPECT_EQ(watch.poll(), "");
  std::ofstream(p) << "solver:\n  iterations: 2\n";
  bumpTime(p, 10);
  const std::string m = watch.poll();
  EXPECT_NE(m.find(p.string() + " changed after start-up"), std::string::npos) << m;
  EXPECT_NE(m.find("restart it to apply the file"), std::string::npos) << m;
  std::ofstream(p) << "solver:\n  iterations: 3\n";
  bumpTime(p, 20);
  EXPECT_EQ(watch.poll(), "") << "reported twice";
  fs::remove(p);
}

TEST(ConfigFileWatch, ARemovedFileIsReported) {
  const fs::path p = freshFile("removed", "threads: {}\n");
  ConfigFileWatch watch(p.string());
  fs::remove(p);
  const std::string m = watch.poll();
  EXPECT_NE(m.find(p.string() + " was removed after start-up"), std::string::npos) << m;
}

TEST(ConfigFileWatch, AnEditThatIsUndoneBeforeThePollIsNoChange) {
  const fs::path p = freshFile("undone", "a: 1\n");
  ConfigFileWatch watch(p.string());
  std::ofstream(p) << "a: 2\n";
  std::ofstream(p) << "a: 1\n";
  bumpTime(p, 5);
  EXPECT_EQ(watch.poll(), "");
  fs::remove(p);
}

}  // namespace
}  // namespace quadmpc::daemon
