#pragma once
// The parallel backward pass's pieces (SolverDDP::backwardPassParallel): the spin barrier its
// threads meet at twice a knot, each thread's work space, and the column split.
#include <immintrin.h>

#include <atomic>
#include <thread>

#include "quadmpc/solver/transition_products.hpp"

namespace quadmpc::solver::detail {

// Threads meet here twice a knot, about 10 µs apart: a futex wake-up (OpenMP's passive barrier)
// costs more than the work between meetings, so the threads spin. After a few thousand spins a
// waiter yields, so a preempted partner (the control thread on its core, a VM stall) costs
// the spinner its time slice rather than the whole slice of the partner.
class SpinBarrier {
 public:
  void reset(int count) {
    count_ = count;
    arrived_.store(0, std::memory_order_relaxed);
    generation_.store(0, std::memory_order_relaxed);
  }
  // `generation` is the caller's own count of barriers passed.
  void wait(int& generation) {
    const int g = generation++;
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == count_ - 1) {
      arrived_.store(0, std::memory_order_relaxed);
      generation_.store(g + 1, std::memory_order_release);
      return;
    }
    for (int spins = 0; generation_.load(std::memory_order_acquire) == g; ++spins) {
      if (spins < 4096) {
        _mm_pause();
      } else {
        std::this_thread::yield();
      }
    }
  }

 private:
  int count_ = 1;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<int> generation_{0};
};

struct BackwardThreadScratch {
  BackwardThreadScratch(int ndx, int nu_max)
      : products(ndx, nu_max), W(Eigen::MatrixXd::Zero(ndx, ndx + nu_max)) {}
  TransitionProducts products;
  Eigen::MatrixXd W;  // V'xx·[Fx Fu] on this thread's columns (the dense path)
};

// Splits columns [0, n) into `parts` contiguous ranges of about equal cost(j), each boundary
// even (so that column pairs are formed as the serial pass forms them). Range p is
// [bounds[p], bounds[p + 1]).
template <typename Cost>
void splitColumns(Eigen::Index n, int parts, const Cost& cost, Eigen::Index* bounds) {
  double total = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) total += cost(j);
  bounds[0] = 0;
  double sum = 0.0;
  Eigen::Index j = 0;
  for (int p = 1; p < parts; ++p) {
    const double target = total * p / parts;
    while (j < n && sum + 0.5 * cost(j) < target) sum += cost(j++);
    Eigen::Index b = j + (j & 1);
    if (b > n) b = n;
    if (b < bounds[p - 1]) b = bounds[p - 1];
    while (j < b) sum += cost(j++);
    bounds[p] = b;
  }
  bounds[parts] = n;
}

}  // namespace quadmpc::solver::detail
