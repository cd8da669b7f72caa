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
  for (int i = 0; i < model.size(); ++i) terms.push_back(model.term(i).cost->createData(shared));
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
    if (!t.active) continue;
    t.cost->calc(*data.terms[i], x, u);
    data.cost += t.weight * data.terms[i]->cost;
  }
}

void CostSum::calcDiff(CostSumData& data, ConstVectorRef x, ConstVectorRef u) const {
  clearWritten(data);
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    const Term& t = terms_[i];
    if (!t.active) continue;
    CostData& d = *data.terms[i];
    t.cost->calcDiff(d, x, u);
    addWeighted(t.weight, d, data);
  }
}

void CostSum::clearWritten(CostSumData& data) {
  detail::clearOnSupport(data.written, data);
  data.written = DerivativeSupport{};
}

// Only where the term's derivatives can be nonzero: most terms touch a block of Lxx or a
// diagonal, and whole ndx × ndx sums per term were a large share of the cost derivatives.
void CostSum::addWeighted(double w, const CostData& d, CostSumData& data) const {
  const DerivativeSupport& s = d.support;
  DerivativeSupport& written = data.written;
  written.u_diagonal =
      s.u ? (written.u ? written.u_diagonal : true) && s.u_diagonal : written.u_diagonal;
  written.x_block = std::max(written.x_block, s.x_block);
  written.x_diagonal = written.x_diagonal || s.x_diagonal;
  written.u = written.u || s.u;
  written.xu = written.xu || s.xu;
  const int n = s.x_block;
  if (n > 0) {
    data.Lx.head(n).noalias() += w * d.Lx.head(n);
    data.Lxx.topLeftCorner(n, n).noalias() += w * d.Lxx.topLeftCorner(n, n);
  }
  if (s.x_diagonal) {
    const int rest = static_cast<int>(d.Lx.size()) - n;
    data.Lx.tail(rest).noalias() += w * d.Lx.tail(rest);
    data.Lxx.diagonal().tail(rest) += w * d.Lxx.diagonal().tail(rest);
  }
  if (s.u) {
    data.Lu.noalias() += w * d.Lu;
    if (s.u_diagonal) {
      data.Luu.diagonal() += w * d.Luu.diagonal();
    } else {
      data.Luu.noalias() += w * d.Luu;
    }
  }
  if (s.xu) data.Lxu.noalias() += w * d.Lxu;
}

std::unique_ptr<CostSumData> CostSum::createData(DataCollectorAbstract* shared) const {
  return std::make_unique<CostSumData>(*this, shared);
}

std::unique_ptr<CostSumData> CostSum::createData(DataCollectorAbstract* shared,
                                                 const CostDerivativeTargets& targets) const {
  return std::make_unique<CostSumData>(*this, shared, targets);
}

}  // namespace quadmpc::solver
