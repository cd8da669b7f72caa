#pragma once
// Copies of cost derivatives (Lx, Lu, Lxx, Luu, Lxu) that are zero outside a known support
// (DerivativeSupport): only the support is read and multiplied. With a hundred knots the rest of
// a 36 × 36 Lxx is memory traffic rather than arithmetic.
#include <Eigen/Core>
#include <algorithm>

#include "quadmpc/solver/derivative_support.hpp"

namespace quadmpc::solver::detail {

template <typename Derivatives>
void clearOnSupport(const DerivativeSupport& s, Derivatives& d) {
  const int n = s.x_block;
  if (n > 0) {
    d.Lx.head(n).setZero();
    d.Lxx.topLeftCorner(n, n).setZero();
  }
  if (s.x_diagonal) {
    const int rest = static_cast<int>(d.Lx.size()) - n;
    d.Lx.tail(rest).setZero();
    d.Lxx.diagonal().tail(rest).setZero();
  }
  if (s.u) {
    d.Lu.setZero();
    if (s.u_diagonal) {
      d.Luu.diagonal().setZero();
    } else {
      d.Luu.setZero();
    }
  }
  if (s.xu) d.Lxu.setZero();
}

// dst ← s·src, also zeroing where dst was written before (written) and the support no longer
// reaches, so dst equals the full s·src. written: where dst may be nonzero; becomes support.
template <typename Source, typename Target>
void scaleOnSupport(double scale, const DerivativeSupport& support, const Source& src, Target& dst,
                    DerivativeSupport& written) {
  if (!(written == support)) clearOnSupport(written, dst);
  const int n = support.x_block;
  if (n > 0) {
    dst.Lx.head(n).noalias() = src.Lx.head(n) * scale;
    dst.Lxx.topLeftCorner(n, n).noalias() = src.Lxx.topLeftCorner(n, n) * scale;
  }
  if (support.x_diagonal) {
    const int rest = static_cast<int>(src.Lx.size()) - n;
    dst.Lx.tail(rest).noalias() = src.Lx.tail(rest) * scale;
    dst.Lxx.diagonal().tail(rest) = src.Lxx.diagonal().tail(rest) * scale;
  }
  if (support.u) {
    dst.Lu.noalias() = src.Lu * scale;
    if (support.u_diagonal) {
      dst.Luu.diagonal() = src.Luu.diagonal() * scale;
    } else {
      dst.Luu.noalias() = src.Luu * scale;
    }
  }
  if (support.xu) dst.Lxu.noalias() = src.Lxu * scale;
  written = support;
}

// Columns [first, end) of Lxx ← src.Lxx, zero outside the support, reading src inside it only:
// each column in one pass (a copied head and zeros, or zeros and the diagonal).
template <typename Source, typename Target>
void copyLxxColumnsOnSupport(const DerivativeSupport& support, const Source& src, Target&& Lxx,
                             Eigen::Index first, Eigen::Index end) {
  const Eigen::Index ndx = Lxx.rows(), n = support.x_block;
  for (Eigen::Index j = first; j < end; ++j) {
    double* out = Lxx.data() + j * Lxx.outerStride();
    const double* in = src.Lxx.data() + j * src.Lxx.outerStride();
    const Eigen::Index head = j < n ? n : 0;
    std::copy_n(in, head, out);
    std::fill(out + head, out + ndx, 0.0);
    if (j >= n && support.x_diagonal) out[j] = in[j];
  }
}

// Columns [first, end) of Luu and Lxu (the control columns) ← src's, zero outside the support.
template <typename Source, typename Target>
void copyControlColumnsOnSupport(const DerivativeSupport& support, const Source& src, Target&& Luu,
                                 Target&& Lxu, Eigen::Index first, Eigen::Index end) {
  for (Eigen::Index a = first; a < end; ++a) {
    if (support.u && !support.u_diagonal) {
      Luu.col(a) = src.Luu.col(a);
    } else {
      Luu.col(a).setZero();
      if (support.u) Luu(a, a) = src.Luu(a, a);
    }
    if (support.xu) {
      Lxu.col(a) = src.Lxu.col(a);
    } else {
      Lxu.col(a).setZero();
    }
  }
}

// Lx, Lu ← src's, zero outside the support.
template <typename Source, typename Target>
void copyGradientOnSupport(const DerivativeSupport& support, const Source& src, Target&& Lx,
                           Target&& Lu) {
  const Eigen::Index ndx = Lx.size(), n = support.x_block;
  std::copy_n(src.Lx.data(), n, Lx.data());
  if (support.x_diagonal) {
    std::copy(src.Lx.data() + n, src.Lx.data() + ndx, Lx.data() + n);
  } else {
    std::fill(Lx.data() + n, Lx.data() + ndx, 0.0);
  }
  if (support.u) {
    Lu = src.Lu;
  } else {
    Lu.setZero();
  }
}

// The five targets ← src (zero outside support), reading src inside the support only.
template <typename Source>
void copyOnSupport(const DerivativeSupport& support, const Source& src, Eigen::VectorXd& Lx,
                   Eigen::VectorXd& Lu, Eigen::MatrixXd& Lxx, Eigen::MatrixXd& Luu,
                   Eigen::MatrixXd& Lxu) {
  copyLxxColumnsOnSupport(support, src, Lxx, 0, Lxx.cols());
  copyGradientOnSupport(support, src, Lx, Lu);
  copyControlColumnsOnSupport(support, src, Luu, Lxu, 0, Luu.cols());
}

}  // namespace quadmpc::solver::detail
