#include "shooting_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "quadmpc/solver/residual.hpp"

namespace quadmpc::solver::test {

namespace {

// Ipopt reads bounds beyond ±1e19 (nlp_lower/upper_bound_inf) as absent.
constexpr double kInfinity = 2e19;

double bound(double b) {
  return std::clamp(b, -kInfinity, kInfinity);
}

}  // namespace

ShootingNlp::ShootingNlp(std::shared_ptr<ShootingProblem> problem, std::vector<Eigen::VectorXd> xs,
                         std::vector<Eigen::VectorXd> us, Hessian hessian)
    : problem_(std::move(problem)),
      hessian_(hessian),
      T_(problem_->T()),
      ndx_(problem_->ndx()),
      reference_(std::move(xs)),
      xs_(reference_),
      us_(std::move(us)) {
  if (static_cast<int>(reference_.size()) != T_ + 1 || static_cast<int>(us_.size()) != T_) {
    throw std::invalid_argument("ShootingNlp: the guess must have T + 1 states and T controls");
  }
  for (int k = 0; k <= T_; ++k) {
    for (ConstraintData* c : data(k).constraints) {
      in_cost_.emplace_back(c, c->in_cost);
      c->in_cost = false;
    }
  }
  findActiveConstraints();
  layOut();
}

ShootingNlp::~ShootingNlp() {
  for (auto& [c, in_cost] : in_cost_) c->in_cost = in_cost;
}

ActionDataAbstract& ShootingNlp::data(int k) const {
  return k < T_ ? problem_->runningData(k) : problem_->terminalData();
}

// A constraint term switched off in its cost sum (CostSum::setActive) is skipped by calc and
// keeps a stale residual; its data says so after a calc (ConstraintData::active). Activity is
// set-up state: it cannot change during a solve.
void ShootingNlp::findActiveConstraints() {
  knots_.resize(static_cast<std::size_t>(T_ + 1));
  problem_->calc(xs_, us_);
  for (int k = 0; k <= T_; ++k) {
    for (const ConstraintData* c : data(k).constraints) {
      knots_[static_cast<std::size_t>(k)].active.push_back(c->active);
    }
  }
}

void ShootingNlp::layOut() {
  int col = 0, row = ndx_;  // rows [0, ndx): the initial state
  for (int k = 0; k <= T_; ++k) {
    Knot& kn = knots_[static_cast<std::size_t>(k)];
    kn.x = col;
    col += ndx_;
    if (k < T_) {
      kn.nu = problem_->runningModel(k).nu();
      kn.u = col;
      col += kn.nu;
    }
    kn.rows = row;
    // Inactive terms get no rows (their multipliers read as zero).
    const auto& constraints = data(k).constraints;
    for (std::size_t c = 0; c < constraints.size(); ++c) {
      if (kn.active[c]) kn.nrows += constraints[c]->set->nr();
      kn.stacked += constraints[c]->set->nr();
    }
    row += kn.nrows;
    if (k < T_) {
      kn.defect = row;
      row += ndx_;
    }
    kn.Jdx = Eigen::MatrixXd::Identity(ndx_, ndx_);
  }
  n_ = col;
  m_ = row;
  z_ = Eigen::VectorXd::Zero(n_);
  for (int k = 0; k < T_; ++k) {
    const Knot& kn = knots_[static_cast<std::size_t>(k)];
    z_.segment(kn.u, kn.nu) = us_[static_cast<std::size_t>(k)];
  }
  blocks_.push_back({Part::kInitial, 0, 0, knots_[0].x, ndx_, ndx_});
  for (int k = 0; k <= T_; ++k) {
    const Knot& kn = knots_[static_cast<std::size_t>(k)];
    if (kn.nrows > 0) {
      blocks_.push_back({Part::kRowsX, k, kn.rows, kn.x, kn.nrows, ndx_});
      if (kn.nu > 0) blocks_.push_back({Part::kRowsU, k, kn.rows, kn.u, kn.nrows, kn.nu});
    }
    if (k < T_) {
      const Knot& next = knots_[static_cast<std::size_t>(k + 1)];
      blocks_.push_back({Part::kDefectX, k, kn.defect, kn.x, ndx_, ndx_});
      if (kn.nu > 0) blocks_.push_back({Part::kDefectU, k, kn.defect, kn.u, ndx_, kn.nu});
      blocks_.push_back({Part::kDefectNext, k, kn.defect, next.x, ndx_, ndx_});
    }
  }
}

void ShootingNlp::evaluate(const Ipopt::Number* z, bool derivatives) {
  const Eigen::Map<const Eigen::VectorXd> point(z, n_);
  if (z_evaluated_.size() == n_ && point == z_evaluated_ &&
      (derivatives_evaluated_ || !derivatives)) {
    return;
  }
  const StateAbstract& state = problem_->state();
  for (int k = 0; k <= T_; ++k) {
    const auto K = static_cast<std::size_t>(k);
    const Knot& kn = knots_[K];
    state.integrate(reference_[K], point.segment(kn.x, ndx_), xs_[K]);
    if (k < T_) us_[K] = point.segment(kn.u, kn.nu);
  }
  if (!derivatives) {
    cost_ = problem_->calc(xs_, us_);
  } else {
    problem_->setDenseTransitions(true);  // the defects' Jacobians read Fx, Fu
    cost_ = problem_->calcAndDiff(xs_, us_);
    Eigen::MatrixXd unused(ndx_, ndx_);
    for (int k = 0; k <= T_; ++k) {
      const auto K = static_cast<std::size_t>(k);
      Knot& kn = knots_[K];
      state.Jintegrate(reference_[K], point.segment(kn.x, ndx_), unused, kn.Jdx, Jacobian::kSecond);
      if (k < T_) {
        kn.J0.resize(ndx_, ndx_);
        kn.J1.resize(ndx_, ndx_);
        state.Jdiff(xs_[K + 1], data(k).xnext, kn.J0, kn.J1);
      }
    }
    J0_initial_.resize(ndx_, ndx_);
    state.Jdiff(xs_[0], problem_->x0(), J0_initial_, unused, Jacobian::kFirst);
  }
  z_evaluated_ = point;
  derivatives_evaluated_ = derivatives;
}

Eigen::MatrixXd ShootingNlp::blockValue(const Block& b) const {
  const Knot& kn = knots_[static_cast<std::size_t>(b.k)];
  const ActionDataAbstract& d = data(b.k);
  switch (b.part) {
    case Part::kInitial:
      return J0_initial_ * kn.Jdx;
    case Part::kRowsX:
    case Part::kRowsU: {
      Eigen::MatrixXd out = Eigen::MatrixXd::Zero(b.rows, b.cols);
      int row = 0;
      for (std::size_t i = 0; i < d.constraints.size(); ++i) {
        if (!kn.active[i]) continue;
        const ResidualData& r = *d.constraints[i]->residual;
        out.middleRows(row, r.r.size()) =
            b.part == Part::kRowsX ? Eigen::MatrixXd(r.Rx * kn.Jdx) : Eigen::MatrixXd(r.Ru);
        row += static_cast<int>(r.r.size());
      }
      return out;
    }
    case Part::kDefectX:
      return kn.J1 * d.Fx * kn.Jdx;
    case Part::kDefectU:
      return kn.J1 * d.Fu;
    case Part::kDefectNext:
      return kn.J0 * knots_[static_cast<std::size_t>(b.k + 1)].Jdx;
  }
  return {};
}

void ShootingNlp::recentre() {
  reference_ = xs_;
  for (const Knot& kn : knots_) z_.segment(kn.x, ndx_).setZero();
  z_evaluated_.resize(0);
  warm_ = true;
}

Eigen::VectorXd ShootingNlp::multipliers(int k) const {
  const Knot& kn = knots_.at(static_cast<std::size_t>(k));
  Eigen::VectorXd y = Eigen::VectorXd::Zero(kn.stacked);
  if (lambda_.size() != m_) return y;
  int from = kn.rows, to = 0;
  const auto& constraints = data(k).constraints;
  for (std::size_t c = 0; c < constraints.size(); ++c) {
    const int n = constraints[c]->set->nr();
    if (kn.active[c]) {
      y.segment(to, n) = lambda_.segment(from, n);
      from += n;
    }
    to += n;
  }
  return y;
}

double ShootingNlp::largestIncrement() const {
  double largest = 0.0;
  for (const Knot& kn : knots_) {
    largest = std::max(largest, z_.segment(kn.x, ndx_).lpNorm<Eigen::Infinity>());
  }
  return largest;
}

bool ShootingNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                               Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = n_;
  m = m_;
  nnz_jac_g = 0;
  for (const Block& b : blocks_) nnz_jac_g += b.rows * b.cols;
  nnz_h_lag = 0;
  if (hessian_ == Hessian::kCost) {
    for (const Knot& kn : knots_) {
      const int nk = ndx_ + kn.nu;
      nnz_h_lag += nk * (nk + 1) / 2;
    }
  }
  index_style = TNLP::C_STYLE;
  return true;
}

bool ShootingNlp::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u,
                                  Ipopt::Index m, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  std::fill(x_l, x_l + n, -kInfinity);
  std::fill(x_u, x_u + n, kInfinity);
  std::fill(g_l, g_l + m, 0.0);  // the initial state and the defects are equalities
  std::fill(g_u, g_u + m, 0.0);
  for (int k = 0; k <= T_; ++k) {
    const Knot& kn = knots_[static_cast<std::size_t>(k)];
    int row = kn.rows;
    const auto& constraints = data(k).constraints;
    for (std::size_t c = 0; c < constraints.size(); ++c) {
      if (!kn.active[c]) continue;
      const ConstraintSet& set = *constraints[c]->set;
      for (int i = 0; i < set.nr(); ++i, ++row) {
        if (set.kind() == ConstraintSet::Kind::kNegativeOrthant) {
          g_l[row] = -kInfinity;
        } else if (set.kind() == ConstraintSet::Kind::kBox) {
          g_l[row] = bound(set.lower()[i]);
          g_u[row] = bound(set.upper()[i]);
        }
      }
    }
  }
  return true;
}

bool ShootingNlp::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                                     Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                                     bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) std::copy(z_.data(), z_.data() + n, x);
  if (init_z) {  // no variable has bounds
    std::fill(z_L, z_L + n, 0.0);
    std::fill(z_U, z_U + n, 0.0);
  }
  if (init_lambda) {
    if (!warm_ || lambda_.size() != m) return false;
    std::copy(lambda_.data(), lambda_.data() + m, lambda);
  }
  return true;
}

bool ShootingNlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  evaluate(x, false);
  obj_value = cost_;
  return std::isfinite(cost_);
}

bool ShootingNlp::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  evaluate(x, true);
  Eigen::Map<Eigen::VectorXd> g(grad_f, n_);
  for (int k = 0; k <= T_; ++k) {
    const Knot& kn = knots_[static_cast<std::size_t>(k)];
    const ActionDataAbstract& d = data(k);
    g.segment(kn.x, ndx_) = kn.Jdx.transpose() * d.Lx;
    if (kn.nu > 0) g.segment(kn.u, kn.nu) = d.Lu;
  }
  return g.allFinite();
}

bool ShootingNlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m,
                         Ipopt::Number* g) {
  evaluate(x, false);
  Eigen::Map<Eigen::VectorXd> out(g, m);
  const StateAbstract& state = problem_->state();
  state.diff(xs_[0], problem_->x0(), out.head(ndx_));
  for (int k = 0; k <= T_; ++k) {
    const Knot& kn = knots_[static_cast<std::size_t>(k)];
    const ActionDataAbstract& d = data(k);
    int row = kn.rows;
    for (std::size_t c = 0; c < d.constraints.size(); ++c) {
      if (!kn.active[c]) continue;
      const Eigen::VectorXd& r = d.constraints[c]->residual->r;
      out.segment(row, r.size()) = r;
      row += static_cast<int>(r.size());
    }
    if (k < T_) {
      state.diff(xs_[static_cast<std::size_t>(k + 1)], d.xnext, out.segment(kn.defect, ndx_));
    }
  }
  return out.allFinite();
}

bool ShootingNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                             Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  // Each block row by row, in the order of blocks_.
  Ipopt::Index e = 0;
  if (values == nullptr) {
    for (const Block& b : blocks_) {
      for (int i = 0; i < b.rows; ++i) {
        for (int j = 0; j < b.cols; ++j, ++e) {
          iRow[e] = b.row + i;
          jCol[e] = b.col + j;
        }
      }
    }
    return true;
  }
  evaluate(x, true);
  for (const Block& b : blocks_) {
    const Eigen::MatrixXd v = blockValue(b);
    for (int i = 0; i < b.rows; ++i) {
      for (int j = 0; j < b.cols; ++j) values[e++] = v(i, j);
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(values, e).allFinite();
}

// The knots' cost Hessians in the increments (Jdxᵀ·Lxx·Jdx, Jdxᵀ·Lxu, Luu), the lower triangle of
// each knot's [δx_k, u_k] block; nothing from the dynamics, the initial-state row or the
// constraints (exact for LQ problems, where they are linear).
bool ShootingNlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
                         Ipopt::Index, const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* iRow,
                         Ipopt::Index* jCol, Ipopt::Number* values) {
  if (hessian_ != Hessian::kCost) return false;
  if (values != nullptr) evaluate(x, true);
  Ipopt::Index e = 0;
  Eigen::MatrixXd H;
  for (int k = 0; k <= T_; ++k) {
    const Knot& kn = knots_[static_cast<std::size_t>(k)];
    const int nk = ndx_ + kn.nu;
    if (values != nullptr) {
      const ActionDataAbstract& d = data(k);
      H.resize(nk, nk);
      H.topLeftCorner(ndx_, ndx_) = kn.Jdx.transpose() * d.Lxx * kn.Jdx;
      if (kn.nu > 0) {
        H.bottomLeftCorner(kn.nu, ndx_) = (kn.Jdx.transpose() * d.Lxu).transpose();
        H.bottomRightCorner(kn.nu, kn.nu) = d.Luu;
      }
    }
    for (int i = 0; i < nk; ++i) {
      for (int j = 0; j <= i; ++j, ++e) {
        if (values == nullptr) {
          iRow[e] = kn.x + i;  // δx_k and u_k are adjacent
          jCol[e] = kn.x + j;
        } else {
          values[e] = obj_factor * H(i, j);
        }
      }
    }
  }
  return true;
}

void ShootingNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n,
                                    const Ipopt::Number* x, const Ipopt::Number*,
                                    const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number*,
                                    const Ipopt::Number* lambda, Ipopt::Number,
                                    const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  status_ = status;
  z_ = Eigen::Map<const Eigen::VectorXd>(x, n);
  lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  evaluate(x, false);
}

}  // namespace quadmpc::solver::test
