#pragma once
// An Ipopt transcription of a ShootingProblem with constraint terms, for cross-checking
// SolverProxDDP against an independent solver (issue 16). Multiple shooting, exactly the problem
// ProxDDP solves:
//   min Σ_k cost_k(x_k, u_k) + cost_T(x_T)
//   s.t. x̄0 ⊖ x_0 = 0,  f(x_k, u_k) ⊖ x_{k+1} = 0,  r(x_k, u_k) ∈ C (every constraint row),
// the knots' costs taken without their constraint terms (ConstraintData::in_cost = false while
// the transcription exists) and the rows as Ipopt constraint bounds (equality: 0 ≤ r ≤ 0,
// negative orthant: r ≤ 0, box: lower ≤ r ≤ upper).
//
// States may live on a manifold: each is a tangent increment around a reference,
// x_k = x̄_k ⊕ δx_k, so the variables are z = [δx_0, u_0, δx_1, u_1, …, δx_T] (knot by knot, a
// banded KKT matrix). Derivatives are the models' analytic calcDiff on the tangent space,
// chained through Jintegrate and Jdiff. No model has second derivatives of its dynamics or
// residuals, so the Hessian of the Lagrangian is either the knots' cost Hessians (Lxx, Lxu, Luu:
// exact for LQ problems, whose dynamics and constraints are linear; for others the Gauss-Newton
// approximation that FDDP and ProxDDP use too) or Ipopt's limited-memory quasi-Newton one. Either
// way the converged point meets Ipopt's KKT tolerances, which use only first derivatives.
#include <IpTNLP.hpp>
#include <memory>
#include <utility>
#include <vector>

#include "quadmpc/solver/activation_augmented_lagrangian.hpp"
#include "quadmpc/solver/shooting_problem.hpp"

namespace quadmpc::solver::test {

class ShootingNlp final : public Ipopt::TNLP {
 public:
  // kCost: the knots' cost Hessians (exact for LQ, Gauss-Newton otherwise); kLimitedMemory:
  // Ipopt's L-BFGS.
  enum class Hessian { kCost, kLimitedMemory };

  // The guess is also the first reference (δx = 0). Sets every constraint's in_cost = false
  // (restored on destruction); constraint terms inactive in the cost sums get no rows.
  ShootingNlp(std::shared_ptr<ShootingProblem> problem, std::vector<Eigen::VectorXd> xs,
              std::vector<Eigen::VectorXd> us, Hessian hessian);
  ~ShootingNlp() override;
  ShootingNlp(const ShootingNlp&) = delete;
  ShootingNlp& operator=(const ShootingNlp&) = delete;

  Hessian hessian() const { return hessian_; }
  bool manifold() const { return problem_->nx() != ndx_; }
  // Moves the references to the last solution (x̄_k ← x̄_k ⊕ δx_k, δx_k ← 0) and makes the next
  // run start there with the last multipliers (Ipopt's warm start), so that a second run works
  // on a chart centred on the optimum.
  void recentre();

  // The last solution (after a run; the guess before).
  const std::vector<Eigen::VectorXd>& xs() const { return xs_; }
  const std::vector<Eigen::VectorXd>& us() const { return us_; }
  double cost() const { return cost_; }
  // Knot k's (k = T: terminal) constraint multipliers, stacked in constraint order, in the
  // Lagrangian f + Σ yᵀ·r convention (Ipopt's): SolverProxDDP::multipliers' units.
  Eigen::VectorXd multipliers(int k) const;
  // Largest |δx| of the last solution: how far the chart was stretched.
  double largestIncrement() const;
  Ipopt::SolverReturn status() const { return status_; }

  // Ipopt::TNLP.
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda,
                          Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess,
              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  // A dense block of the constraint Jacobian: rows × cols at (row, col), of what for knot k.
  enum class Part { kInitial, kRowsX, kRowsU, kDefectX, kDefectU, kDefectNext };
  struct Block {
    Part part;
    int k, row, col, rows, cols;
  };
  struct Knot {
    int x = 0, u = 0;          // offsets of δx_k and u_k in z
    int nu = 0;                // 0 at the terminal knot
    int defect = -1;           // first row of f(x_k, u_k) ⊖ x_{k+1} (-1: terminal)
    int rows = 0, nrows = 0;   // first row of the active constraints and their count
    int stacked = 0;           // rows of all the knot's constraints, active or not
    std::vector<bool> active;  // per constraint of the knot's data
    Eigen::MatrixXd Jdx;       // ∂(x̄_k ⊕ δx_k)/∂δx_k at the current point
    Eigen::MatrixXd J0, J1;    // of diff(x_{k+1}, f(x_k, u_k)) by x_{k+1} and by f
  };

  ActionDataAbstract& data(int k) const;
  // Sets xs_, us_ from z and evaluates the knots (values; derivatives too when asked) unless
  // that was done at this z already.
  void evaluate(const Ipopt::Number* z, bool derivatives);
  void findActiveConstraints();
  void layOut();
  Eigen::MatrixXd blockValue(const Block& b) const;

  std::shared_ptr<ShootingProblem> problem_;
  Hessian hessian_;
  int T_, ndx_, n_ = 0, m_ = 0;
  std::vector<Knot> knots_;
  std::vector<Block> blocks_;
  std::vector<Eigen::VectorXd> reference_;  // x̄_k
  std::vector<Eigen::VectorXd> xs_, us_;
  Eigen::VectorXd z_;            // the current point (δx, u)
  Eigen::VectorXd z_evaluated_;  // where the knots were last evaluated
  bool derivatives_evaluated_ = false;
  Eigen::MatrixXd J0_initial_;                             // ∂(x̄0 ⊖ x_0)/∂x_0
  Eigen::VectorXd lambda_;                                 // last multipliers (warm start)
  std::vector<std::pair<ConstraintData*, bool>> in_cost_;  // to restore
  bool warm_ = false;
  double cost_ = 0.0;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
};

}  // namespace quadmpc::solver::test
