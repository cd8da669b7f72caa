#pragma once
// The daemon's own threads, each with a name (top -H, /proc/PID/task/*/comm) and a stack of a
// chosen size. Under mlockall every page of a thread's stack is resident, and glibc's default
// stack is 8 MB; std::thread cannot be given another.
#include <pthread.h>

#include <functional>
#include <memory>
#include <string>

namespace quadmpc::daemon {

class DaemonThread {
 public:
  DaemonThread() = default;
  // Starts fn on a new thread called `name` (the kernel keeps 15 characters) with a stack of
  // stack_kb kB. Throws std::system_error when the thread cannot be created.
  DaemonThread(const std::string& name, int stack_kb, std::function<void()> fn);
  DaemonThread(DaemonThread&& other) noexcept;
  DaemonThread& operator=(DaemonThread&& other) noexcept;
  DaemonThread(const DaemonThread&) = delete;
  DaemonThread& operator=(const DaemonThread&) = delete;
  ~DaemonThread();  // joins a thread not yet joined

  bool joinable() const { return started_; }
  void join();

 private:
  pthread_t thread_{};
  bool started_ = false;
};

// The stack of threads started from now on without a size of their own: the libraries'
// (Cyclone DDS, spdlog, the OpenMP team). Throws std::system_error.
void setDefaultThreadStack(int stack_kb);

}  // namespace quadmpc::daemon
