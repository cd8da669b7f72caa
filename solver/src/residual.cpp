#include "quadmpc/solver/residual.hpp"

#include <stdexcept>

#include "quadmpc/solver/cost.hpp"

namespace quadmpc::solver {

ResidualData::ResidualData(const ResidualModelAbstract& model, DataCollectorAbstract* shared_data)
    : r(Eigen::VectorXd::Zero(model.nr())),
      Rx(Eigen::MatrixXd::Zero(model.nr(), model.state().ndx())),
      Ru(Eigen::MatrixXd::Zero(model.nr(), model.nu())),
      shared(shared_data) {}

ResidualModelAbstract::ResidualModelAbstract(std::shared_ptr<const StateAbstract> state, int nr,
                                             int nu)
    : state_(std::move(state)), nr_(nr), nu_(nu) {
  if (!state_) throw std::invalid_argument("Residual: null state");
  if (nr <= 0 || nu < 0) throw std::invalid_argument("Residual: bad dimensions");
}

std::unique_ptr<ResidualData> ResidualModelAbstract::createData(
    DataCollectorAbstract* shared) const {
  return std::make_unique<ResidualData>(*this, shared);
}

DerivativeSupport ResidualModelAbstract::derivativeSupport() const {
  return DerivativeSupport::all(state().ndx());
}

void ResidualModelAbstract::gaussNewton(const ResidualData& R, const ActivationData& A,
                                        CostData& c) const {
  c.Lx.noalias() = R.Rx.transpose() * A.Ar;
  c.Lu.noalias() = R.Ru.transpose() * A.Ar;
  c.ArrRx.noalias() = A.Arr.asDiagonal() * R.Rx;
  c.ArrRu.noalias() = A.Arr.asDiagonal() * R.Ru;
  c.Lxx.noalias() = R.Rx.transpose() * c.ArrRx;
  c.Luu.noalias() = R.Ru.transpose() * c.ArrRu;
  c.Lxu.noalias() = R.Rx.transpose() * c.ArrRu;
}

ResidualState::ResidualState(std::shared_ptr<const StateAbstract> state,
                             const Eigen::VectorXd& xref, int nu)
    : ResidualModelAbstract(state, state ? state->ndx() : 0, nu), xref_(xref) {
  if (xref.size() != this->state().nx()) {
    throw std::invalid_argument("ResidualState: reference must have size nx");
  }
}

void ResidualState::setReference(ConstVectorRef xref) {
  if (xref.size() != xref_.size()) throw std::invalid_argument("ResidualState: wrong size");
  xref_ = xref;
}

void ResidualState::calc(ResidualData& data, ConstVectorRef x, ConstVectorRef) const {
  state().diff(xref_, x, data.r);
}

std::unique_ptr<ResidualData> ResidualState::createData(DataCollectorAbstract* shared) const {
  auto data = ResidualModelAbstract::createData(shared);
  // Outside the state's dense block Rx is constant (identity): written once here, and calcDiff
  // refreshes the block only.
  state().Jdiff(xref_, xref_, data->Rx, data->Rx, Jacobian::kSecond);
  return data;
}

void ResidualState::calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef) const {
  // Only ∂(x ⊖ xref)/∂x is needed; the first-argument Jacobian is unused.
  const int nb = state().jacobianDenseBlock();
  if (nb >= state().ndx()) {
    state().Jdiff(xref_, x, data.Rx, data.Rx, Jacobian::kSecond);
  } else {
    state().JdiffDenseBlock(xref_, x, data.Rx.topLeftCorner(nb, nb), Jacobian::kSecond);
  }
}

void ResidualState::gaussNewton(const ResidualData& R, const ActivationData& A, CostData& c) const {
  const int nb = state().jacobianDenseBlock();
  if (nb >= state().ndx()) {
    ResidualModelAbstract::gaussNewton(R, A, c);
    return;
  }
  // Rx = blkdiag(B, I) with B the leading nb × nb block: only B needs products. Off the block
  // and the diagonal, Lxx keeps the zeros it was created with (derivativeSupport).
  const Eigen::Index rest = R.Rx.cols() - nb;
  c.Lx.tail(rest) = A.Ar.tail(rest);
  c.Lxx.diagonal().tail(rest) = A.Arr.tail(rest);
  if (nb == 6) {
    // A free flyer's block, at a size known to the compiler: the products are unrolled instead
    // of going through Eigen's run-time-sized loops (most of this function's work).
    const Eigen::Matrix<double, 6, 6> B = R.Rx.topLeftCorner<6, 6>();
    const Eigen::Matrix<double, 6, 6> ArrB = A.Arr.head<6>().asDiagonal() * B;
    c.Lx.head<6>().noalias() = B.transpose() * A.Ar.head<6>();
    c.Lxx.topLeftCorner<6, 6>().noalias() = B.transpose() * ArrB;
    return;
  }
  const auto B = R.Rx.topLeftCorner(nb, nb);
  c.Lx.head(nb).noalias() = B.transpose() * A.Ar.head(nb);
  c.ArrRx.topLeftCorner(nb, nb).noalias() = A.Arr.head(nb).asDiagonal() * B;
  c.Lxx.topLeftCorner(nb, nb).noalias() = B.transpose() * c.ArrRx.topLeftCorner(nb, nb);
}

DerivativeSupport ResidualState::derivativeSupport() const {
  const int nb = state().jacobianDenseBlock();
  if (nb >= state().ndx()) return ResidualModelAbstract::derivativeSupport();
  DerivativeSupport s;
  s.x_block = nb;
  s.x_diagonal = true;
  return s;
}

ResidualControl::ResidualControl(std::shared_ptr<const StateAbstract> state,
                                 const Eigen::VectorXd& uref)
    : ResidualModelAbstract(std::move(state), static_cast<int>(uref.size()),
                            static_cast<int>(uref.size())),
      uref_(uref) {}

void ResidualControl::setReference(ConstVectorRef uref) {
  if (uref.size() != uref_.size()) throw std::invalid_argument("ResidualControl: wrong size");
  uref_ = uref;
}

void ResidualControl::calc(ResidualData& data, ConstVectorRef, ConstVectorRef u) const {
  data.r.noalias() = u - uref_;
}

std::unique_ptr<ResidualData> ResidualControl::createData(DataCollectorAbstract* shared) const {
  auto data = ResidualModelAbstract::createData(shared);
  data->Ru.setIdentity();  // constant: calcDiff has nothing to write
  return data;
}

void ResidualControl::calcDiff(ResidualData&, ConstVectorRef, ConstVectorRef) const {}

// The x derivatives and Luu's off-diagonal keep their initial zeros (derivativeSupport).
void ResidualControl::gaussNewton(const ResidualData&, const ActivationData& A, CostData& c) const {
  c.Lu = A.Ar;
  c.Luu.diagonal() = A.Arr;
}

DerivativeSupport ResidualControl::derivativeSupport() const {
  DerivativeSupport s;
  s.u = true;
  s.u_diagonal = true;
  return s;
}

}  // namespace quadmpc::solver
