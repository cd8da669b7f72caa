#pragma once
// Residuals of a multibody knot's kinematics. They read the placements, the world joint
// Jacobian and the world body velocities that the knot's dynamics computed
// (MultibodySharedData), and write Jacobians on the state manifold (ndx = 2·nv columns).
// References change in place, without allocation.
#include <memory>
#include <span>
#include <vector>

#include "quadmpc/solver/multibody/shared_data.hpp"
#include "quadmpc/solver/multibody/state_multibody.hpp"
#include "quadmpc/solver/residual.hpp"

namespace quadmpc::solver {

// Base class: checks at createData that the knot is a multibody knot.
class ResidualModelMultibody : public ResidualModelAbstract {
 public:
  ResidualModelMultibody(std::shared_ptr<const StateMultibody> state, int nr, int nu);
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  const dynamics::Model& robot() const { return *model_; }

 protected:
  // Gauss-Newton products for residuals of the configuration only (Rx = [Rq, 0], Ru = 0), as
  // frame positions and the CoM, whose Rq columns outside dofs (distinct, < nv) are zero: with
  // 3 rows only the entries of Lx and the rows/columns of Lxx at dofs are written (the rest
  // keeps its initial zeros); other row counts take the dense default.
  void configurationGaussNewton(const ResidualData& data, const ActivationData& activation,
                                CostData& cost, std::span<const int> dofs) const;
  // What configurationGaussNewton writes: Lx, Lxx in their q entries / q block.
  DerivativeSupport configurationSupport() const;
  // 0, 1, …, nv − 1: every dof, for residuals with dense Rq.
  std::span<const int> allDofs() const { return all_dofs_; }

 private:
  std::shared_ptr<const dynamics::Model> model_;
  std::vector<int> all_dofs_;
};

// r = p_frame − p_ref: the frame origin's world position error (3, world axes).
class ResidualFrameTranslation final : public ResidualModelMultibody {
 public:
  ResidualFrameTranslation(std::shared_ptr<const StateMultibody> state, int frame,
                           const Eigen::Vector3d& reference, int nu);
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  // Products over the path's dofs only (9 of 18 for a quadruped's foot).
  void gaussNewton(const ResidualData& data, const ActivationData& activation,
                   CostData& cost) const override {
    configurationGaussNewton(data, activation, cost, path_dofs_);
  }
  DerivativeSupport derivativeSupport() const override { return configurationSupport(); }
  void setReference(const Eigen::Vector3d& reference) { reference_ = reference; }
  const Eigen::Vector3d& reference() const { return reference_; }
  int frame() const { return frame_; }

 private:
  int frame_;
  Eigen::Vector3d reference_;
  // The dofs on the frame's path to the root, ascending: the only columns of Rq that can be
  // nonzero (the others stay at the zeros ResidualData starts with).
  std::vector<int> path_dofs_;
};

// r = [v; ω] − ref: the frame's spatial velocity at its origin with world axes
// (LOCAL_WORLD_ALIGNED), 6 rows.
class ResidualFrameVelocity final : public ResidualModelMultibody {
 public:
  ResidualFrameVelocity(std::shared_ptr<const StateMultibody> state, int frame,
                        const Eigen::Matrix<double, 6, 1>& reference, int nu);
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void setReference(const Eigen::Matrix<double, 6, 1>& reference) { reference_ = reference; }

 private:
  int frame_;
  Eigen::Matrix<double, 6, 1> reference_;
};

// r = c − c_ref: the centre of mass in the world (3).
class ResidualCoMPosition final : public ResidualModelMultibody {
 public:
  ResidualCoMPosition(std::shared_ptr<const StateMultibody> state, const Eigen::Vector3d& reference,
                      int nu);
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void gaussNewton(const ResidualData& data, const ActivationData& activation,
                   CostData& cost) const override {
    configurationGaussNewton(data, activation, cost, allDofs());
  }
  DerivativeSupport derivativeSupport() const override { return configurationSupport(); }
  void setReference(const Eigen::Vector3d& reference) { reference_ = reference; }
  const Eigen::Vector3d& reference() const { return reference_; }

 private:
  Eigen::Vector3d reference_;
};

// r = [v_base; ω_base] − ref, the floating base's velocity in the base frame (the first six
// entries of v), 6 rows. Weight the rows with ActivationWeightedQuad to track only some of them
// (e.g. vx, vy and the yaw rate of a velocity command).
class ResidualBaseVelocity final : public ResidualModelMultibody {
 public:
  ResidualBaseVelocity(std::shared_ptr<const StateMultibody> state,
                       const Eigen::Matrix<double, 6, 1>& reference, int nu);
  // The Jacobian is constant: set here, once.
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void setReference(const Eigen::Matrix<double, 6, 1>& reference) { reference_ = reference; }

 private:
  Eigen::Matrix<double, 6, 1> reference_;
};

// r = q_joints (nj rows): combine with ActivationQuadraticBarrier(lower, upper) for joint
// position limits (jointLimitsActivation builds it from the model's limits).
class ResidualJointPosition final : public ResidualModelMultibody {
 public:
  ResidualJointPosition(std::shared_ptr<const StateMultibody> state, int nu);
  // The Jacobian is constant: set here, once.
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
};

// r = v_joints (nj rows), for joint velocity limits.
class ResidualJointVelocity final : public ResidualModelMultibody {
 public:
  ResidualJointVelocity(std::shared_ptr<const StateMultibody> state, int nu);
  // The Jacobian is constant: set here, once.
  std::unique_ptr<ResidualData> createData(DataCollectorAbstract* shared) const override;
  void calc(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
  void calcDiff(ResidualData& data, ConstVectorRef x, ConstVectorRef u) const override;
};

// Fills data.com/data.Jcom (and the subtree masses/centres) of pin from its placements and world
// joint Jacobian, without another kinematics pass.
void centerOfMassFromKinematics(const dynamics::Model& model, dynamics::Data& pin, bool jacobian);

}  // namespace quadmpc::solver
