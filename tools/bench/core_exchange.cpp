#include "core_exchange.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace quadmpc::bench {
namespace {

constexpr int kSize = 36 * 36;

// Turn-taking on one counter: thread `side` (0 or 1) may go when turn % 2 == side.
struct Turns {
  alignas(64) std::atomic<long> turn{0};
  void await(long n) const {
    while (turn.load(std::memory_order_acquire) < n) {
    }
  }
  void pass() { turn.fetch_add(1, std::memory_order_acq_rel); }
};

double sumAndWrite(std::array<double, kSize>& m, int side, double value) {
  double s = 0.0;
  for (double x : m) s += x;
  for (int k = side * kSize / 2; k < (side + 1) * kSize / 2; ++k)
    m[static_cast<std::size_t>(k)] = value;
  return s;
}

}  // namespace

double coreExchangeMicroseconds(int rounds) {
  alignas(64) static std::array<double, kSize> matrix{};
  Turns turns;
  std::atomic<double> sink{0.0};
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(rounds));
  std::thread other([&] {
    double s = 0.0;
    for (long r = 0; r < rounds; ++r) {
      turns.await(2 * r + 1);
      s += sumAndWrite(matrix, 1, static_cast<double>(r));
      turns.pass();
    }
    sink.store(s);
  });
  double s = 0.0;
  for (long r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    s += sumAndWrite(matrix, 0, static_cast<double>(r));
    turns.pass();
    turns.await(2 * r + 2);
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  other.join();
  sink.store(sink.load() + s);
  std::sort(us.begin(), us.end());
  return us[us.size() / 2];
}

}  // namespace quadmpc::bench
