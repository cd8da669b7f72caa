#pragma once
// Discrete-time action model (Crocoddyl semantics): the model is read-only and may be shared by
// many knots and threads; every knot owns one ActionDataAbstract with all its work space
// preallocated, so calc/calcDiff never allocate.
#include <memory>
#include <vector>

#include "quadmpc/solver/derivative_support.hpp"
#include "quadmpc/solver/scratch.hpp"
#include "quadmpc/solver/state.hpp"

namespace quadmpc::solver {

class ActionModelAbstract;
struct ConstraintData;

// Factored form of the transition Jacobians of a second-order step x⁺ = x ⊕ δ(x, u) with
//   δ = [c·v + hq·a; hv·a],  a = a(x, u) of size nv  (symplectic Euler: c = dt, hq = dt², hv = dt):
//   [Fx Fu] = [Jx 0] + Jδ·([N 0] + H·[Ax Au]),  N = [0 c·I; 0 0],  H = [hq·I; hv·I],
// where Jx, Jδ are the state's integrate Jacobians, identity outside their leading nb × nb block
// (StateAbstract::jacobianDenseBlock) and Ax = ∂a/∂x (nv × ndx), Au = ∂a/∂u (nv × nu). The
// backward pass uses it to replace ndx-wide products with V'xx by nv-wide ones. Integrators fill
// it in calcDiff next to the dense Fx, Fu (which stay the reference); valid = false means
// "use the dense Jacobians".
struct TransitionFactors {
  bool valid = false;
  int nb = 0;
  double c = 0.0, hq = 0.0, hv = 0.0;
  // Leading nb × nb blocks are read; the pointed-to matrices belong to the same knot's data.
  const Eigen::MatrixXd* Jx = nullptr;   // ndx × ndx
  const Eigen::MatrixXd* Jdx = nullptr;  // ndx × ndx
  const RowMatrixXd* Ax = nullptr;       // nv × ndx
  const RowMatrixXd* Au = nullptr;       // nv × nu
};

// The work space of the model's calls is the ScratchBinding's (scratch.hpp).
struct ActionDataAbstract : ScratchBinding {
  explicit ActionDataAbstract(const ActionModelAbstract& model);
  virtual ~ActionDataAbstract() = default;

  double cost = 0.0;
  Eigen::VectorXd xnext;      // nx: f(x, u)
  Eigen::MatrixXd Fx;         // ndx × ndx: ∂f/∂x on the manifold
  Eigen::MatrixXd Fu;         // ndx × nu
  Eigen::VectorXd Lx;         // ndx
  Eigen::VectorXd Lu;         // nu
  Eigen::MatrixXd Lxx;        // ndx × ndx
  Eigen::MatrixXd Luu;        // nu × nu
  Eigen::MatrixXd Lxu;        // ndx × nu
  Eigen::VectorXd r;          // nr: stacked residual, when the model exposes one
  TransitionFactors factors;  // optional factored Fx, Fu (see above)
  // Whether calcDiff forms the dense Fx, Fu where it also fills valid factors. A solver that
  // reads only the factors turns it off: the dense ndx × ndx product is then neither computed
  // nor written (a tenth of a knot's derivative work), and Fx, Fu keep older values.
  bool dense_transitions = true;
  // Where Lx … Lxu may be nonzero after calcDiff (zero elsewhere): everywhere unless the model
  // knows better (the Euler step of a cost sum), so that readers can skip the rest.
  DerivativeSupport cost_support;
  // The knot's constraints (augmented-Lagrangian terms of its cost sums), filled at createData
  // by models that have them; ProxDDP reads and sets their multipliers through these.
  std::vector<ConstraintData*> constraints;
};

class ActionModelAbstract {
 public:
  ActionModelAbstract(std::shared_ptr<const StateAbstract> state, int nu, int nr = 0);
  virtual ~ActionModelAbstract() = default;

  // Running knot: next state and cost.
  virtual void calc(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const = 0;
  // Terminal knot: cost of x only; the default evaluates the running form with u = 0.
  virtual void calc(ActionDataAbstract& data, ConstVectorRef x) const;
  // Derivatives at the point of the last calc on this data.
  virtual void calcDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const = 0;
  virtual void calcDiff(ActionDataAbstract& data, ConstVectorRef x) const;
  // Values and derivatives together; models that share work between them override this.
  virtual void calcAndDiff(ActionDataAbstract& data, ConstVectorRef x, ConstVectorRef u) const;
  virtual void calcAndDiff(ActionDataAbstract& data, ConstVectorRef x) const;

  virtual std::shared_ptr<ActionDataAbstract> createData() const;
  // How the knot's cost weighs its constraint terms as a running knot: the Euler step's dt (its
  // cost is the rate's integral), 1 for discrete models. ProxDDP reports the multipliers times
  // it (the KKT multipliers).
  virtual double constraintWeight() const { return 1.0; }
  // Adds the entries the model's calls get() from their data's scratch (set-up, allocates).
  // Models without work space shared between knots do nothing.
  virtual void reserveScratch(Scratch& scratch) const;

  const StateAbstract& state() const { return *state_; }
  const std::shared_ptr<const StateAbstract>& statePtr() const { return state_; }
  int nu() const { return nu_; }
  int nr() const { return nr_; }

  // Control bounds (box lb ≤ u ≤ ub); used by the box-constrained solver.
  void setControlBounds(const Eigen::VectorXd& lb, const Eigen::VectorXd& ub);
  bool hasControlLimits() const { return has_control_limits_; }
  const Eigen::VectorXd& controlLowerBound() const { return u_lb_; }
  const Eigen::VectorXd& controlUpperBound() const { return u_ub_; }

 protected:
  // A zero control of size nu, for the terminal forms.
  const Eigen::VectorXd& zeroControl() const { return u_zero_; }

 private:
  std::shared_ptr<const StateAbstract> state_;
  int nu_;
  int nr_;
  Eigen::VectorXd u_zero_;
  Eigen::VectorXd u_lb_;
  Eigen::VectorXd u_ub_;
  bool has_control_limits_ = false;
};

}  // namespace quadmpc::solver
