#pragma once
// FDDP with control bounds (Mastalli et al. 2022): on feasible iterations the gains of each
// bounded knot come from the box QP min ½δuᵀQuu·δu + Quᵀδu s.t. lb − ū ≤ δu ≤ ub − ū, with the
// feedback restricted to the free controls; the forward pass clamps every control to its bounds.
#include "quadmpc/solver/box_qp.hpp"
#include "quadmpc/solver/solver_fddp.hpp"

namespace quadmpc::solver {

class SolverBoxFDDP : public SolverFDDP {
 public:
  explicit SolverBoxFDDP(std::shared_ptr<ShootingProblem> problem);

 protected:
  bool computeGains(int t) override;
  bool forwardPass(double alpha) override;

 private:
  BoxQP qp_;
  Eigen::VectorXd du_lb_, du_ub_, xinit_;
};

}  // namespace quadmpc::solver
