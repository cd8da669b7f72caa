// The backward pass on several threads (issue 17): each knot's Riccati step split by columns.
//
// Why by columns and not by legs of the horizon: a leg solved before the value function at its
// end is known must carry that value as a parameter, which about doubles the leg's work, and the
// exact gains then need a second, per-knot correction. Worse, Box-FDDP's gains come from a box
// QP whose active set depends on the value gradient at the next knot, so a leg's parametric
// solution is not the solution of the box-constrained problem at all. Splitting the knot's own
// work — the columns of Q = [Fx Fu]ᵀ·V'·[Fx Fu] + L, then the columns of K and of the new V — keeps
// every number the serial pass forms (the gains are the serial gains to rounding) for FDDP,
// Box-FDDP and ProxDDP alike, at the price of two meetings of the threads per knot.
//
// Per knot, each thread of the team:
//   A. forms its range of Q's x columns from V' = V_{k+1}; the last thread, the owner, takes
//      fewer of them and also forms the u columns, the gradient q and the gains (knotGains, the
//      serial pass's own: FDDP's Cholesky, Box-FDDP's box QP);                   — barrier —
//   B. forms its range of Vxx's columns and Vx's rows (updateValueColumns, also the serial
//      pass's), mirrors its rows into the upper triangle and regularizes its diagonal.
//                                                                                 — barrier —
// The owner adds the gap term Vxx·f̄ of the knot just finished at the start of its next
// phase A, when Vxx is whole.
#include <algorithm>
#include <atomic>
#include <cmath>

#include "backward_team.hpp"
#include "quadmpc/solver/dense_kernels.hpp"
#include "quadmpc/solver/solver_ddp.hpp"
#include "scale_on_support.hpp"
#include "thread_team.hpp"

namespace quadmpc::solver {

namespace {

using Index = Eigen::Index;

// Q's columns [first, end) (x columns, then u columns) ← the knot's cost derivatives, zero
// outside their support: the serial pass's copyOnSupport, by columns.
void copyCostColumns(const ActionDataAbstract& d, QBlocks Q, Index first, Index end) {
  const Index ndx = Q.xx.rows();
  detail::copyLxxColumnsOnSupport(d.cost_support, d, Q.xx, first, std::min(end, ndx));
  detail::copyControlColumnsOnSupport(d.cost_support, d, Q.uu, Q.xu,
                                      std::max<Index>(first, ndx) - ndx, end - ndx);
}

// C(j:, j) += (Fᵀ·W)(j:, j − first) for the columns j ∈ [first, first + W.cols()) of C: the
// lower triangle's part of those columns. (Eigen's triangular product update wants a square
// target, so the square block on the diagonal and the rectangle below it are two products.)
void addLowerColumns(MatrixRef C, ConstMatrixRef F, ConstMatrixRef W, Index first) {
  const Index n = W.cols(), below = C.rows() - first - n;
  C.block(first, first, n, n).triangularView<Eigen::Lower>() +=
      F.middleCols(first, n).transpose() * W;
  if (below > 0) {
    C.block(first + n, first, below, n).noalias() += F.rightCols(below).transpose() * W;
  }
}

// Q += [Fx Fu]ᵀ·V'·[Fx Fu] on the target columns [first, end) from the dense Jacobians, and
// q += [Fx Fu]ᵀ·V'x when `gradient`.
void accumulateDenseColumns(const ActionDataAbstract& d, const Eigen::MatrixXd& Vxx,
                            const Eigen::VectorXd& Vx, QBlocks Q, Index first, Index end,
                            bool gradient, Eigen::MatrixXd& W) {
  const Index ndx = Q.xx.rows();
  const Index x_end = std::min(end, ndx);
  if (first < x_end) {
    const Index n = x_end - first;
    auto Wx = W.leftCols(n);
    Wx.noalias() = Vxx * d.Fx.middleCols(first, n);
    addLowerColumns(Q.xx, d.Fx, Wx, first);
  }
  const Index a0 = std::max(first, ndx) - ndx, a1 = end - ndx;
  if (a0 < a1) {
    const Index n = a1 - a0;
    auto Wu = W.leftCols(n);
    Wu.noalias() = Vxx * d.Fu.middleCols(a0, n);
    Q.xu.middleCols(a0, n).noalias() += d.Fx.transpose() * Wu;
    addLowerColumns(Q.uu, d.Fu, Wu, a0);
  }
  if (gradient) {
    Q.x.noalias() += d.Fx.transpose() * Vx;
    Q.u.noalias() += d.Fu.transpose() * Vx;
  }
}

double median(const double* samples, int n) {
  double sorted[16];
  std::copy_n(samples, n, sorted);
  std::sort(sorted, sorted + n);
  return sorted[n / 2];
}

// kAuto considers the split at all: two meetings of the threads per knot (about 0.4 µs each on
// this project's 2-core VM) against halving a Riccati step of about ndx³ + ndx²·nu
// multiply-adds, which below ndx ≈ 16 is too short for that.
bool autoCandidate(const ShootingProblem& problem, int min_ndx) {
  return problem.threads() >= 2 && problem.ndx() >= min_ndx;
}

}  // namespace

bool SolverDDP::parallelBackwardActive() const {
  if (parallel_riccati == ParallelRiccati::kOff || problem_->threads() < 2) return false;
  if (parallel_riccati == ParallelRiccati::kOn) return true;
  if (!autoCandidate(*problem_, auto_parallel_min_ndx)) return false;
  const RiccatiTrial& r = riccati_trial_;
  if (r.choice >= 0) return r.choice == 1;
  return r.parallel_count < r.serial_count;  // alternate while measuring
}

ParallelRiccati SolverDDP::parallelRiccatiChoice() const {
  if (parallel_riccati != ParallelRiccati::kAuto) return parallel_riccati;
  if (!autoCandidate(*problem_, auto_parallel_min_ndx)) return ParallelRiccati::kOff;
  const int c = riccati_trial_.choice;
  return c < 0 ? ParallelRiccati::kAuto : (c == 1 ? ParallelRiccati::kOn : ParallelRiccati::kOff);
}

double SolverDDP::serialBackwardMedian() const {
  const RiccatiTrial& r = riccati_trial_;
  return r.choice < 0 ? 0.0 : median(r.serial, RiccatiTrial::kPasses);
}

double SolverDDP::parallelBackwardMedian() const {
  const RiccatiTrial& r = riccati_trial_;
  return r.choice < 0 ? 0.0 : median(r.parallel, RiccatiTrial::kPasses);
}

void SolverDDP::recordBackwardTime(bool parallel, double seconds) {
  RiccatiTrial& r = riccati_trial_;
  if (parallel_riccati != ParallelRiccati::kAuto || r.choice >= 0) return;
  if (parallel) {
    if (r.parallel_count < RiccatiTrial::kPasses) r.parallel[r.parallel_count++] = seconds;
  } else if (r.serial_count < RiccatiTrial::kPasses) {
    r.serial[r.serial_count++] = seconds;
  }
  if (r.serial_count == RiccatiTrial::kPasses && r.parallel_count == RiccatiTrial::kPasses) {
    // Parallel only when clearly faster: the two medians of eight passes each differ by a few
    // per cent from run to run on a quiet machine.
    r.choice =
        median(r.parallel, RiccatiTrial::kPasses) < 0.95 * median(r.serial, RiccatiTrial::kPasses)
            ? 1
            : 0;
  }
}

bool SolverDDP::backwardPassParallel() {
  const int T = problem_->T();
  const Index ndx = problem_->ndx();
  const auto last = static_cast<std::size_t>(T);
  startBackwardPass();

  const int team = std::min(problem_->threads(), static_cast<int>(backward_scratch_.size()));
  // A failure found in phase A (the owner's gains or gap sum) or in phase B: two flags, each
  // read only right after the barrier that ends its phase, so that every thread stops at the
  // same barrier (with one flag, a fast thread's next phase could set it before a slow thread
  // read it after the previous barrier).
  std::atomic<bool> failed_a{false}, failed_b{false};

  detail::runTeam(
      team, [&](int parts) { backward_barrier_->reset(parts); },
      [&](int id, int parts) {
        const bool owner = id == parts - 1;  // the u columns, the gradient and the gains
        detail::BackwardThreadScratch& s = *backward_scratch_[static_cast<std::size_t>(id)];
        int generation = 0;
        Index bounds[detail::kMaxBackwardThreads + 1];

        // Knot i's gap term Vx += Vxx·f̄ (the serial pass's), once every thread is past the knot:
        // Vxx is whole then, and hot in this thread's cache for the next knot's products.
        auto addGap = [&](std::size_t i) {
          if (!is_feasible_) addGapTerm(i);
          return std::isfinite(Vx_[i].lpNorm<Eigen::Infinity>());
        };

        for (int t = T - 1; t >= 0; --t) {
          const auto i = static_cast<std::size_t>(t);
          const ActionDataAbstract& d = problem_->runningData(t);
          const Index nu = nu_[i];
          QBlocks Q{Vxx_[i], Qxu_[i], Quu_[i], Vx_[i], Qu_[i]};

          // A. Q's x columns split among the threads; the owner (last) takes fewer of them, for it
          // also forms the u columns, the gradient and the gains.
          const double gains_cost =
              nu > 0 ? static_cast<double>(nu * (2 * ndx + nu) + nu * nu) : 0.0;
          detail::splitColumns(
              ndx + 1, parts,
              [&](Index j) {
                return j < ndx ? static_cast<double>(2 * ndx - j)
                               : static_cast<double>(nu * (2 * ndx) + 2 * ndx) + gains_cost;
              },
              bounds);
          bounds[parts] = ndx;  // (the owner's range ends at the u columns' end, below)
          for (int p = 1; p < parts; ++p) bounds[p] = std::min(bounds[p], ndx);
          const Index a0 = bounds[id], a1 = owner ? ndx + nu : bounds[id + 1];
          if (owner && i + 1 < last && !addGap(i + 1)) failed_a.store(true);
          copyCostColumns(d, Q, a0, a1);
          if (owner) detail::copyGradientOnSupport(d.cost_support, d, Q.x, Q.u);
          if (use_transition_factors && d.factors.valid) {
            s.products.accumulateColumns(d.factors, Vxx_[i + 1], Vx_[i + 1], Q, a0, a1, owner);
          } else {
            accumulateDenseColumns(d, Vxx_[i + 1], Vx_[i + 1], Q, a0, a1, owner, s.W);
          }
          // The serial pass's gains, whole, on this thread (computeGains: FDDP's Cholesky or
          // Box-FDDP's box QP), and the gradient Qu − Quu·k that every thread's Vx rows take.
          if (owner && nu > 0 && !knotGains(t)) failed_a.store(true);
          backward_barrier_->wait(generation);
          if (failed_a.load(std::memory_order_relaxed)) break;

          // B. Vx's rows and Vxx's columns, split among all.
          detail::splitColumns(
              ndx, parts, [&](Index j) { return static_cast<double>(nu + (ndx - j) * (nu + 2)); },
              bounds);
          const Index b0 = bounds[id], b1 = bounds[id + 1];
          Eigen::MatrixXd& Vxx = Vxx_[i];
          Eigen::VectorXd& Vx = Vx_[i];
          if (nu > 0 && b0 < b1) updateValueColumns(t, b0, b1);
          // The upper triangle's rows [b0, b1): the transpose of this thread's columns below them
          // (the rectangle right of its square, then the square's own upper part).
          const Index n = b1 - b0;
          if (n > 0) {
            Vxx.block(b0, b1, n, ndx - b1) = Vxx.block(b1, b0, ndx - b1, n).transpose();
            for (Index j = b0; j < b1; ++j) {
              for (Index r = j + 1; r < b1; ++r) Vxx(j, r) = Vxx(r, j);
            }
            if (!std::isnan(xreg_)) Vxx.diagonal().segment(b0, n).array() += xreg_;
            if (!std::isfinite(Vxx.block(b0, b0, ndx - b0, n).lpNorm<Eigen::Infinity>()) ||
                !std::isfinite(Vx.segment(b0, n).lpNorm<Eigen::Infinity>())) {
              failed_b.store(true);
            }
          }
          backward_barrier_->wait(generation);
          if (failed_b.load(std::memory_order_relaxed)) break;
        }
        if (owner && T > 0 && !failed_a.load() && !failed_b.load() && !addGap(0)) {
          failed_b.store(true);
        }
      });
  return !failed_a.load() && !failed_b.load();
}

}  // namespace quadmpc::solver
