#include "quadmpc/solver/action_lq.hpp"

#include <memory>
#include <stdexcept>

#include "quadmpc/solver/state_vector.hpp"

namespace quadmpc::solver {

namespace {

int checkedStateSize(const LinearQuadraticTerms& t) {
  const auto nx = t.A.rows();
  const auto nu = t.B.cols();
  const bool ok = t.A.cols() == nx && t.B.rows() == nx && t.c.size() == nx && t.Q.rows() == nx &&
                  t.Q.cols() == nx && t.R.rows() == nu && t.R.cols() == nu && t.N.rows() == nx &&
                  t.N.cols() == nu && t.q.size() == nx && t.r.size() == nu && nx > 0;
  if (!ok) throw std::invalid_argument("ActionModelLQ: inconsistent dimensions");
  return static_cast<int>(nx);
}

}  // namespace

ActionDataLQ::ActionDataLQ(const ActionModelLQ& model)
    : ActionDataAbstract(model),
      Qx_half(Eigen::VectorXd::Zero(model.state().ndx())),
      Ru(Eigen::VectorXd::Zero(model.nu())) {
  if (model.extra() != nullptr) {
    extra = model.extra()->createData(&shared);
    constraints = extra->constraints;
  }
}

ActionModelLQ::ActionModelLQ(LinearQuadraticTerms terms, std::shared_ptr<CostSum> extra)
    : ActionModelAbstract(std::make_shared<StateVector>(checkedStateSize(terms)),
                          static_cast<int>(terms.B.cols())),
      terms_(std::move(terms)),
      extra_(std::move(extra)) {
  if (extra_ && (extra_->nu() != nu() || extra_->state().ndx() != state().ndx())) {
    throw std::invalid_argument("ActionModelLQ: the extra terms' dimensions disagree");
  }
}

std::shared_ptr<ActionDataAbstract> ActionModelLQ::createData() const {
  return std::make_shared<ActionDataLQ>(*this);
}

void ActionModelLQ::addExtra(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const {
  if (!extra_) return;
  CostSumData& e = *static_cast<ActionDataLQ&>(data).extra;
  extra_->calc(e, x, u);
  data.cost += e.cost;
}

void ActionModelLQ::addExtraDerivatives(ActionDataAbstract& data, ConstVectorRef x,
                                        ConstVectorRef u) const {
  if (!extra_) return;
  CostSumData& e = *static_cast<ActionDataLQ&>(data).extra;
  extra_->calcDiff(e, x, u);
  data.Lx += e.Lx;
  data.Lu += e.Lu;
  data.Lxx += e.Lxx;
  data.Luu += e.Luu;
  data.Lxu += e.Lxu;
}

void ActionModelLQ::calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const {
  const auto& t = terms_;
  data.xnext = t.c;
  data.xnext.noalias() += t.A * x;
  data.xnext.noalias() += t.B * u;
  // cost = xᵀ(½Qx + Nu) + ½uᵀRu + qᵀx + rᵀu.
  auto& d = static_cast<ActionDataLQ&>(data);
  d.Qx_half.noalias() = t.Q * x;
  d.Qx_half *= 0.5;
  d.Qx_half.noalias() += t.N * u;
  d.Ru.noalias() = t.R * u;
  data.cost = x.dot(d.Qx_half) + 0.5 * u.dot(d.Ru) + t.q.dot(x) + t.r.dot(u);
  addExtra(data, x, u);
}

void ActionModelLQ::calc(ActionDataAbstract& data, ConstVectorRef x) const {
  data.xnext = x;
  auto& d = static_cast<ActionDataLQ&>(data);
  d.Qx_half.noalias() = terms_.Q * x;
  data.cost = 0.5 * x.dot(d.Qx_half) + terms_.q.dot(x);
  addExtra(data, x, zeroControl());
}

void ActionModelLQ::calcDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const {
  const auto& t = terms_;
  data.Fx = t.A;
  data.Fu = t.B;
  data.Lx = t.q;
  data.Lx.noalias() += t.Q * x;
  data.Lx.noalias() += t.N * u;
  data.Lu = t.r;
  data.Lu.noalias() += t.R * u;
  data.Lu.noalias() += t.N.transpose() * x;
  data.Lxx = t.Q;
  data.Luu = t.R;
  data.Lxu = t.N;
  addExtraDerivatives(data, x, u);
}

void ActionModelLQ::calcDiff(ActionDataAbstract& data, ConstVectorRef x) const {
  data.Fx.setIdentity();
  data.Fu.setZero();
  data.Lx = terms_.q;
  data.Lx.noalias() += terms_.Q * x;
  data.Lu.setZero();
  data.Lxx = terms_.Q;
  data.Luu.setZero();
  data.Lxu.setZero();
  addExtraDerivatives(data, x, zeroControl());
  // A terminal knot has no control: the extra terms' u parts do not apply.
  data.Lu.setZero();
  data.Luu.setZero();
  data.Lxu.setZero();
}

}  // namespace quadmpc::solver
