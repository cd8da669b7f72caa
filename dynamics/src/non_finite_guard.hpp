#pragma once
// The entry and exit of the public algorithms that write Data's branch-sparse matrices (see
// Data::tainted): a call that finds the Data tainted restores its zeros first, and a call whose
// arguments or results are not all finite leaves it tainted. A sum is finite only if every term
// is (a NaN or an Inf term makes it NaN or infinite; overflowing finite terms only cost a
// needless restore), and it vectorizes: Eigen's allFinite costs ten times as much here.
#include <cmath>

#include "quadmpc/dynamics/data.hpp"

namespace quadmpc::dynamics::detail {

inline void beginGuardedCall(Data& data) {
  if (!data.tainted) return;
  data.restoreZeros();
  data.tainted = false;
}

template <typename... Values>
void endGuardedCall(Data& data, const Values&... values) {
  if (!(std::isfinite(values.sum()) && ...)) data.tainted = true;
}

}  // namespace quadmpc::dynamics::detail
