#pragma once
// Random constrained LQ problems for the ProxDDP tests, and their dense KKT solution: the whole
// horizon's variables z = [x₀ … x_T, u₀ … u_{T−1}] in one Eigen solve of
//   [H Gᵀ; G 0]·[z; y] = [−h; −g₀]
// for the cost ½zᵀHz + hᵀz and the equality rows G·z + g₀ = 0 (initial state, dynamics and the
// constraint rows taken as equalities). Multipliers follow the Lagrangian f + yᵀ·(G·z + g₀).
#include <Eigen/Dense>
#include <random>
#include <vector>

#include "quadmpc/solver/constraint_set.hpp"
#include "quadmpc/solver/cost_sum.hpp"
#include "quadmpc/solver/residual_linear.hpp"
#include "quadmpc/solver/state_vector.hpp"
#include "solver_test_models.hpp"

namespace quadmpc::solver::test {

struct ConstrainedLQ {
  int nx = 0, nu = 0, T = 0;
  Eigen::VectorXd x0;
  std::vector<LinearQuadraticTerms> knots;  // T running + terminal
  // Constraint rows C·x + D·u + d ∈ set per knot (T + 1; the terminal's D is unused, and a knot
  // with no rows has C.rows() == 0).
  std::vector<Eigen::MatrixXd> C, D;
  std::vector<Eigen::VectorXd> d;
  std::shared_ptr<ShootingProblem> problem;
};

// nc rows at each running knot (nc ≤ nu keeps random equalities feasible), terminal_nc on the
// final state. Inequality rows get offsets that leave part of them active at the optimum.
inline ConstrainedLQ makeConstrainedLQ(std::mt19937& rng, int nx, int nu, int T, int nc,
                                       int terminal_nc, ConstraintSet::Kind kind,
                                       double mu_default = 1e-2) {
  ConstrainedLQ p;
  p.nx = nx;
  p.nu = nu;
  p.T = T;
  p.x0 = randomVector(rng, nx);
  auto state = std::make_shared<StateVector>(nx);
  std::vector<ShootingProblem::ModelPtr> running;
  std::shared_ptr<const ActionModelAbstract> terminal;
  for (int k = 0; k <= T; ++k) {
    const bool last = k == T;
    p.knots.push_back(randomLQ(rng, nx, nu, last));
    const int rows = last ? terminal_nc : nc;
    p.C.push_back(randomMatrix(rng, rows, nx));
    p.D.push_back(last ? Eigen::MatrixXd::Zero(rows, nu) : randomMatrix(rng, rows, nu));
    p.d.push_back(kind == ConstraintSet::Kind::kEquality ? randomVector(rng, rows, 0.5)
                                                         : randomVector(rng, rows, 0.3));
    std::shared_ptr<CostSum> extra;
    if (rows > 0) {
      extra = std::make_shared<CostSum>(state, nu);
      auto residual = std::make_shared<ResidualLinear>(state, p.C.back(), p.D.back(), p.d.back());
      auto set = kind == ConstraintSet::Kind::kEquality ? ConstraintSet::equality(rows)
                                                        : ConstraintSet::negativeOrthant(rows);
      extra->addConstraint("rows", residual, set, mu_default);
    }
    auto model = std::make_shared<ActionModelLQ>(p.knots.back(), extra);
    if (last) {
      terminal = model;
    } else {
      running.push_back(model);
    }
  }
  p.problem = std::make_shared<ShootingProblem>(p.x0, std::move(running), terminal);
  return p;
}

struct DenseSolution {
  std::vector<Eigen::VectorXd> xs, us;
  std::vector<Eigen::VectorXd> costates;  // multiplier of x₀ = x̄₀ and of each x_{k+1} = f(x_k, u_k)
  std::vector<Eigen::VectorXd> y;         // the constraint rows' multipliers per knot
};

// The KKT solution with, at each knot, the rows `rows[k]` (indices into its constraint rows) as
// equalities; every row when rows is empty.
inline DenseSolution denseKKT(const ConstrainedLQ& p,
                              const std::vector<std::vector<int>>& rows = {}) {
  const int nx = p.nx, nu = p.nu, T = p.T;
  const int nz = (T + 1) * nx + T * nu;
  auto xi = [&](int k) { return k * nx; };
  auto ui = [&](int k) { return (T + 1) * nx + k * nu; };
  std::vector<std::vector<int>> use(static_cast<std::size_t>(T + 1));
  int ng = (T + 1) * nx;
  for (int k = 0; k <= T; ++k) {
    const auto K = static_cast<std::size_t>(k);
    if (rows.empty()) {
      for (int i = 0; i < p.C[K].rows(); ++i) use[K].push_back(i);
    } else {
      use[K] = rows[K];
    }
    ng += static_cast<int>(use[K].size());
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nz, nz), G = Eigen::MatrixXd::Zero(ng, nz);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(nz), g0 = Eigen::VectorXd::Zero(ng);
  for (int k = 0; k <= T; ++k) {
    const auto& t = p.knots[static_cast<std::size_t>(k)];
    H.block(xi(k), xi(k), nx, nx) = t.Q;
    h.segment(xi(k), nx) = t.q;
    if (k < T) {
      H.block(ui(k), ui(k), nu, nu) = t.R;
      H.block(xi(k), ui(k), nx, nu) = t.N;
      H.block(ui(k), xi(k), nu, nx) = t.N.transpose();
      h.segment(ui(k), nu) = t.r;
    }
  }
  // x₀ − x̄₀ = 0; x_{k+1} − A·x_k − B·u_k − c = 0.
  G.block(0, 0, nx, nx).setIdentity();
  g0.head(nx) = -p.x0;
  for (int k = 0; k < T; ++k) {
    const auto& t = p.knots[static_cast<std::size_t>(k)];
    const int r = (k + 1) * nx;
    G.block(r, xi(k + 1), nx, nx).setIdentity();
    G.block(r, xi(k), nx, nx) = -t.A;
    G.block(r, ui(k), nx, nu) = -t.B;
    g0.segment(r, nx) = -t.c;
  }
  int r = (T + 1) * nx;
  for (int k = 0; k <= T; ++k) {
    const auto K = static_cast<std::size_t>(k);
    for (int i : use[K]) {
      G.block(r, xi(k), 1, nx) = p.C[K].row(i);
      if (k < T) G.block(r, ui(k), 1, nu) = p.D[K].row(i);
      g0[r] = p.d[K][i];
      ++r;
    }
  }
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(nz + ng, nz + ng);
  kkt.topLeftCorner(nz, nz) = H;
  kkt.topRightCorner(nz, ng) = G.transpose();
  kkt.bottomLeftCorner(ng, nz) = G;
  Eigen::VectorXd rhs(nz + ng);
  rhs << -h, -g0;
  const Eigen::VectorXd sol = kkt.fullPivLu().solve(rhs);
  DenseSolution out;
  for (int k = 0; k <= T; ++k) out.xs.push_back(sol.segment(xi(k), nx));
  for (int k = 0; k < T; ++k) out.us.push_back(sol.segment(ui(k), nu));
  for (int k = 0; k <= T; ++k) out.costates.push_back(sol.segment(nz + k * nx, nx));
  r = nz + (T + 1) * nx;
  for (int k = 0; k <= T; ++k) {
    const auto K = static_cast<std::size_t>(k);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(p.C[K].rows());
    for (int i : use[K]) y[i] = sol[r++];
    out.y.push_back(y);
  }
  return out;
}

}  // namespace quadmpc::solver::test
