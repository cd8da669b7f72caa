#pragma once
// The q12 robot and manifold finite differences for the multibody solver tests.
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/urdf.hpp"
#include "quadmpc/solver/multibody/locomotion_problem.hpp"
#include "quadmpc/solver/multibody/state_multibody.hpp"
#include "quadmpc/solver/multibody/walking_benchmark.hpp"
#include "quadmpc/solver/state_vector.hpp"
#include "test_paths.hpp"

namespace quadmpc::solver::test {

inline std::shared_ptr<const dynamics::Model> q12Model() {
  static const auto model = std::make_shared<const dynamics::Model>(
      dynamics::buildModelFromUrdf(quadmpc::test::source_path("config/robots/q12/robot.urdf")));
  return model;
}

inline const char* const kQ12Feet[4] = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};

// Stance masks, bit i = foot i of LF, RF, LH, RH. A trot pairs diagonal feet.
inline constexpr StanceMask kAll = 0b1111;
inline constexpr StanceMask kLfRh = 0b1001;
inline constexpr StanceMask kRfLh = 0b0110;

// 40 knots: 4 on all feet, 12 on LF+RH, 4 on all, 12 on RF+LH, 8 on all.
inline std::vector<StanceMask> trotSchedule() {
  std::vector<StanceMask> s;
  auto add = [&](StanceMask m, int n) {
    for (int i = 0; i < n; ++i) s.push_back(m);
  };
  add(kAll, 4);
  add(kLfRh, 12);
  add(kAll, 4);
  add(kRfLh, 12);
  add(kAll, 8);
  return s;
}

// The locomotion problem of the q12's feet, `knots` knots of 10 ms, default weights.
inline LocomotionSettings q12Settings(int knots) {
  LocomotionSettings settings;
  settings.feet = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};
  settings.knots = knots;
  settings.dt = 0.01;
  return settings;
}

// The standing pose of the robot's description: base 0.2848 m up, hip 0, thigh 0.9, calf -1.8.
inline Eigen::VectorXd q12StandingState(const dynamics::Model& model) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nq + model.nv);
  x.head(model.nq) = dynamics::neutral(model);
  x[2] = 0.2848;
  for (int leg = 0; leg < 4; ++leg) {
    x[7 + 3 * leg + 1] = 0.9;
    x[7 + 3 * leg + 2] = -1.8;
  }
  return x;
}

inline Eigen::VectorXd randomState(const dynamics::Model& model, std::mt19937& rng,
                                   double vscale = 1.0) {
  std::uniform_real_distribution<double> uni(-vscale, vscale);
  Eigen::VectorXd x(model.nq + model.nv);
  x.head(model.nq) = dynamics::randomConfiguration(model, rng);
  for (int i = 0; i < model.nv; ++i) x[model.nq + i] = uni(rng);
  return x;
}

// Central differences of f along the manifold: column k is (f(x ⊕ h·e_k) − f(x ⊖ h·e_k)) / 2h,
// with f's values in a vector space.
inline Eigen::MatrixXd manifoldJacobian(
    const StateAbstract& state, const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
    const Eigen::VectorXd& x, double h = 1e-6) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), state.ndx());
  Eigen::VectorXd xp(state.nx()), xm(state.nx());
  for (int k = 0; k < state.ndx(); ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(state.ndx());
    e[k] = h;
    state.integrate(x, e, xp);
    state.integrate(x, -e, xm);
    J.col(k) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

// Max-norm error of an analytic Jacobian relative to its size (at least 1).
inline double relativeError(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  const double scale = std::max(1.0, numeric.lpNorm<Eigen::Infinity>());
  return (analytic - numeric).lpNorm<Eigen::Infinity>() / scale;
}

// Crocoddyl's walking benchmark on q12 (108 knots).
inline WalkingBenchmark q12Walk() {
  WalkingBenchmarkOptions options;
  options.feet = {kQ12Feet[0], kQ12Feet[1], kQ12Feet[2], kQ12Feet[3]};
  return buildWalkingBenchmark(q12Model(), q12StandingState(*q12Model()), options);
}

}  // namespace quadmpc::solver::test
