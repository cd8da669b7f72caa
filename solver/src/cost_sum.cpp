#include "quadmpc/solver/cost_sum.hpp"

#include <algorithm>
#include <stdexcept>

#include "scale_on_support.hpp"

namespace quadmpc::solver {

CostSumData::CostSumData(const CostSum& model, DataCollectorAbstract* shared)
    : CostSumData(model, shared,
                  CostDerivativeTargets{&own_.Lx, &own_.Lu, &own_.Lxx, &own_.Luu, &own_.Lxu}) {}

CostSumData::CostSumData(const CostSum& model, DataCollectorAbstract* shared,
                         const CostDerivativeTargets& targets)
    : Lx(*targets.Lx), Lu(*targets.Lu), Lxx(*targets.Lxx), Luu(*targets.Luu), Lxu(*targets.Lxu) {
  const int ndx = model.state().ndx(), nu = model.nu();
  Lx = Eigen::VectorXd::Zero(ndx);
  Lu = Eigen::VectorXd::Zero(nu);
  Lxx = Eigen::MatrixXd::Zero(ndx, ndx);
  Luu = Eigen::MatrixXd::Zero(nu, nu);
  Lxu = Eigen::MatrixXd::Zero(ndx, nu);
  terms.reserve(static_cast<std::size_t>(model.size()));
  for (int i = 0; i < model.size(); ++i) {
    terms.push_back(model.term(i).cost->createData(shared));
    if (model.term(i).constraint) {
      auto* c = static_cast<ConstraintData*>(terms.back()->activation.get());
      c->residual = terms.back()->residual.get();
      constraints.push_back(c);
    }
  }
}

CostSum::CostSum(std::shared_ptr<const StateAbstract> state, int nu)
    : state_(std::move(state)), nu_(nu) {
  if (!state_) throw std::invalid_argument("CostSum: null state");
}

int CostSum::addTerm(const std::string& name, std::shared_ptr<CostModelResidual> cost,
                     double weight, bool active) {
  if (!cost) throw std::invalid_argument("CostSum: null cost '" + name + "'");
  if (termIndex(name) >= 0) throw std::invalid_argument("CostSum: duplicate term '" + name + "'");
  if (cost->nu() != nu_ || cost->state().ndx() != state_->ndx()) {
    throw std::invalid_argument("CostSum: term '" + name + "' has mismatched dimensions");
  }
  terms_.push_back(Term{name, std::move(cost), weight, active});
  return size() - 1;
}

int CostSum::addConstraint(const std::string& name, std::shared_ptr<ResidualModelAbstract> residual,
                           ConstraintSet set, double mu_default, bool active) {
  if (!residual) throw std::invalid_argument("CostSum: null residual '" + name + "'");
  if (residual->nr() != set.nr()) {
    throw std::invalid_argument("CostSum: constraint '" + name +
                                "': residual and set sizes differ");
  }
  auto activation = std::make_shared<ActivationAugmentedLagrangian>(std::move(set), mu_default);
  const int index = addTerm(
      name, std::make_shared<CostModelResidual>(std::move(residual), activation), 1.0, active);
  terms_.back().constraint = true;
  return index;
}

int CostSum::constraintCount() const {
  return static_cast<int>(
      std::count_if(terms_.begin(), terms_.end(), [](const Term& t) { return t.constraint; }));
}

ActivationAugmentedLagrangian& CostSum::constraintActivation(int index) const {
  const Term& t = term(index);
  if (!t.constraint) throw std::invalid_argument("CostSum: '" + t.name + "' is not a constraint");
  return static_cast<ActivationAugmentedLagrangian&>(t.cost->activation());
}

int CostSum::termIndex(std::string_view name) const {
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (terms_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

CostSum::Term& CostSum::term(std::string_view name) {
  const int index = termIndex(name);
  if (index < 0) throw std::out_of_range("CostSum: no term named '" + std::string(name) + "'");
  return terms_[static_cast<std::size_t>(index)];
}

void CostSum::calc(CostSumData& data, ConstVectorRef x, ConstVectorRef u) const {
  data.cost = 0.0;
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    if (!t.active) {
      if (t.constraint) {
        // Reads as satisfied, so the solver's multiplier updates and reports skip it.
        ActivationData& a = *data.terms[i]->activation;
        a.a = 0.0;
        a.Ar.setZero();
        static_cast<ConstraintData&>(a).violation = 0.0;
        static_cast<ConstraintData&>(a).active = false;
      }
      continue;
    }
    if (t.constraint) static_cast<ConstraintData&>(*data.terms[i]->activation).active = true;
    t.cost->calc(*data.terms[i], x, u);
    data.cost += t.weight * data.terms[i]->cost;
  }
}

namespace {

DerivativeSupport unite(const DerivativeSupport& a, const DerivativeSupport& b) {
  DerivativeSupport s;
  s.x_block = std::max(a.x_block, b.x_block);
  s.x_diagonal = a.x_diagonal || b.x_diagonal;
  s.u = a.u || b.u;
  s.u_diagonal = s.u && (!a.u || a.u_diagonal) && (!b.u || b.u_diagonal);
  s.xu = a.xu || b.xu;
  return s;
}

// Whether everything inner lets be nonzero lies in outer (conservatively: a diagonal of inner
// beyond outer's block counts as outside unless outer has the diagonal too).
bool contains(const DerivativeSupport& outer, const DerivativeSupport& inner) {
  return inner.x_block <= outer.x_block && (!inner.x_diagonal || outer.x_diagonal) &&
         (!inner.u || (outer.u && (inner.u_diagonal || !outer.u_diagonal))) &&
         (!inner.xu || outer.xu);
}

// The parts of the sums no term has written yet in this calcDiff: the first term to reach one
// assigns it (w·term) instead of adding to zeros, so the sums need no clearing beforehand.
struct Unwritten {
  bool x_block = true;  // Lx's head, Lxx's leading block (the union's x_block)
  bool x_tail = true;   // Lx's entries and Lxx's diagonal beyond the union's block
  bool u = true;        // Lu
  bool uu = true;       // Luu (its diagonal when the union's is diagonal)
  bool xu = true;       // Lxu
};

// Assigns or adds w·block.
template <typename Target, typename Source>
void put(bool assign, double w, Target&& target, const Source& source) {
  if (assign) {
    target.noalias() = w * source;
  } else {
    target.noalias() += w * source;
  }
}

// The leading n × n blocks, column by column: plain loops the compiler vectorizes, with less
// set-up a column than Eigen's expressions of run-time size.
void putBlock(bool assign, double w, int n, Eigen::MatrixXd& target,
              const Eigen::MatrixXd& source) {
  for (Eigen::Index j = 0; j < n; ++j) {
    double* __restrict out = target.data() + j * target.outerStride();
    const double* __restrict in = source.data() + j * source.outerStride();
    if (assign) {
      for (int i = 0; i < n; ++i) out[i] = w * in[i];
    } else {
      for (int i = 0; i < n; ++i) out[i] += w * in[i];
    }
  }
}

// data += w·(term derivatives) over the term's support only (most terms touch a block of Lxx or
// a diagonal; whole ndx × ndx sums per term were a large share of the cost derivatives).
// block: the union's x_block, which only the first term handed in may reach.
void accumulate(double w, const CostData& d, int block, Unwritten& unwritten, CostSumData& data) {
  const DerivativeSupport& s = d.support;
  const int n = s.x_block;
  if (n > 0) {
    const bool assign = unwritten.x_block;  // only when n is the union's block
    put(assign, w, data.Lx.head(n), d.Lx.head(n));
    putBlock(assign, w, n, data.Lxx, d.Lxx);
  }
  unwritten.x_block = false;
  if (s.x_diagonal) {
    // Inside the union's block (written by the first term) the diagonal adds; beyond it, the
    // first term with a diagonal assigns.
    const int inside = block - n;
    data.Lx.segment(n, inside).noalias() += w * d.Lx.segment(n, inside);
    data.Lxx.diagonal().segment(n, inside) += w * d.Lxx.diagonal().segment(n, inside);
    const int rest = static_cast<int>(d.Lx.size()) - block;
    put(unwritten.x_tail, w, data.Lx.tail(rest), d.Lx.tail(rest));
    put(unwritten.x_tail, w, data.Lxx.diagonal().tail(rest), d.Lxx.diagonal().tail(rest));
    unwritten.x_tail = false;
  }
  if (s.u) {
    put(unwritten.u, w, data.Lu, d.Lu);
    if (s.u_diagonal) {
      put(unwritten.uu, w, data.Luu.diagonal(), d.Luu.diagonal());
    } else {
      put(unwritten.uu, w, data.Luu, d.Luu);
    }
    unwritten.u = unwritten.uu = false;
  }
  if (s.xu) {
    put(unwritten.xu, w, data.Lxu, d.Lxu);
    unwritten.xu = false;
  }
}

}  // namespace

void CostSum::calcDiff(CostSumData& data, ConstVectorRef x, ConstVectorRef u) const {
  DerivativeSupport support;
  std::size_t widest = terms_.size();  // the first active term of the largest x_block
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    if (!t.active) continue;
    CostData& d = *data.terms[i];
    t.cost->calcDiff(d, x, u);
    support = unite(support, d.support);
    if (widest == terms_.size() || d.support.x_block > data.terms[widest]->support.x_block) {
      widest = i;
    }
  }
  // What the last evaluation wrote and this one will not assign (a term switched off) is
  // zeroed; so is Luu where a diagonal term would assign only its diagonal.
  if (!contains(support, data.written)) detail::clearOnSupport(data.written, data);
  Unwritten unwritten;
  if (support.u && !support.u_diagonal) {
    data.Luu.setZero();
    unwritten.uu = false;
  }
  // The widest term first: it assigns the union's whole block. The sums' order of addition
  // differs from the terms' by rounding only.
  if (widest < terms_.size()) {
    accumulate(terms_[widest].weight, *data.terms[widest], support.x_block, unwritten, data);
  }
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (!terms_[i].active || i == widest) continue;
    accumulate(terms_[i].weight, *data.terms[i], support.x_block, unwritten, data);
  }
  data.written = support;
}

std::unique_ptr<CostSumData> CostSum::createData(DataCollectorAbstract* shared) const {
  return std::make_unique<CostSumData>(*this, shared);
}

std::unique_ptr<CostSumData> CostSum::createData(DataCollectorAbstract* shared,
                                                 const CostDerivativeTargets& targets) const {
  return std::make_unique<CostSumData>(*this, shared, targets);
}

}  // namespace quadmpc::solver
