#include "quadmpc/daemon/daemon_thread.hpp"

#include <pthread.h>

#include <system_error>
#include <utility>

namespace quadmpc::daemon {
namespace {

void* runFunction(void* arg) {
  const std::unique_ptr<std::function<void()>> fn(static_cast<std::function<void()>*>(arg));
  (*fn)();
  return nullptr;
}

void check(int error, const char* what) {
  if (error != 0) throw std::system_error(error, std::generic_category(), what);
}

}  // namespace

DaemonThread::DaemonThread(const std::string& name, int stack_kb, std::function<void()> fn) {
  pthread_attr_t attr;
  check(pthread_attr_init(&attr), "pthread_attr_init");
  const int e = pthread_attr_setstacksize(&attr, static_cast<std::size_t>(stack_kb) * 1024);
  if (e != 0) {
    pthread_attr_destroy(&attr);
    check(e, ("stack of " + std::to_string(stack_kb) + " kB for thread " + name).c_str());
  }
  auto owned = std::make_unique<std::function<void()>>(std::move(fn));
  const int created = pthread_create(&thread_, &attr, runFunction, owned.get());
  pthread_attr_destroy(&attr);
  check(created, ("pthread_create " + name).c_str());
  owned.release();  // runFunction owns it now
  started_ = true;
  pthread_setname_np(thread_, name.substr(0, 15).c_str());
}

DaemonThread::DaemonThread(DaemonThread&& other) noexcept
    : thread_(other.thread_), started_(std::exchange(other.started_, false)) {}

DaemonThread& DaemonThread::operator=(DaemonThread&& other) noexcept {
  if (this != &other) {
    join();
    thread_ = other.thread_;
    started_ = std::exchange(other.started_, false);
  }
  return *this;
}

DaemonThread::~DaemonThread() {
  join();
}

void DaemonThread::join() {
  if (!started_) return;
  pthread_join(thread_, nullptr);
  started_ = false;
}

void setDefaultThreadStack(int stack_kb) {
  pthread_attr_t attr;
  check(pthread_attr_init(&attr), "pthread_attr_init");
  int e = pthread_attr_setstacksize(&attr, static_cast<std::size_t>(stack_kb) * 1024);
  if (e == 0) e = pthread_setattr_default_np(&attr);
  pthread_attr_destroy(&attr);
  check(e, ("default thread stack of " + std::to_string(stack_kb) + " kB").c_str());
}

}  // namespace quadmpc::daemon
