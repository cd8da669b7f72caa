#pragma once
// The newest plan as the viewers see it: the planned configurations and contacts of each knot,
// copied by the solver thread (no allocation: fixed arrays) into a triple buffer for the I/O
// thread, which turns it into feet positions and publishes it (viewer_publisher.hpp).
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "quadmpc/daemon/policy.hpp"
#include "quadmpc/daemon/robot_dimensions.hpp"

namespace quadmpc::daemon {

struct PlanPreview {
  std::int64_t t0_ns = 0;  // time of knot 0, CLOCK_MONOTONIC
  double dt = 0.0;
  int n = 0;  // knots 0..n (n + 1 configurations)
  std::uint64_t seq = 0;
  std::array<Eigen::Matrix<double, kNq, 1>, kMaxKnots + 1> q;
  std::array<ContactMask, kMaxKnots + 1> contacts{};

  // From a published policy; the last knot keeps the contacts of the one before it.
  void copyFrom(const Policy& policy) {
    t0_ns = policy.t0_ns;
    dt = policy.dt;
    n = policy.n;
    seq = policy.seq;
    for (int k = 0; k <= n; ++k) {
      q[k] = policy.xs[k].head<kNq>();
      contacts[k] = policy.contacts[k < n ? k : n - 1];
    }
  }
};

}  // namespace quadmpc::daemon
