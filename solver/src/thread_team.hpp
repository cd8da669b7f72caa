#pragma once
// Runs a parallel region of the solver: setup(count) on one thread, then body(id, count) on each
// of the team's `count` threads (at most `threads`). With OpenMP normally; with std::thread when
// built with QUADMPC_TEAM_STD_THREADS (the tsan preset), because ThreadSanitizer cannot see the
// synchronization inside Debian's libgomp, which is not instrumented, and would report every
// fork and join as a race.
#include <omp.h>

#ifdef QUADMPC_TEAM_STD_THREADS
#include <thread>
#include <vector>
#endif

namespace quadmpc::solver::detail {

template <typename Setup, typename Body>
void runTeam(int threads, Setup&& setup, Body&& body) {
#ifdef QUADMPC_TEAM_STD_THREADS
  setup(threads);
  std::vector<std::thread> workers;
  for (int id = 1; id < threads; ++id)
    workers.emplace_back([&body, id, threads] { body(id, threads); });
  body(0, threads);
  for (std::thread& w : workers) w.join();
#else
#pragma omp parallel num_threads(threads)
  {
    const int count = omp_get_num_threads();
#pragma omp single
    setup(count);
    body(omp_get_thread_num(), count);
  }
#endif
}

}  // namespace quadmpc::solver::detail
