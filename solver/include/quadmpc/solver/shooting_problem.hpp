#pragma once
// A multiple-shooting problem: initial state x0, T running knots (models may differ per knot and
// may be shared between knots) and a terminal knot. Every knot owns its data. calc/calcDiff run
// the knots in parallel with OpenMP (static schedule); each knot writes only its own data and the
// total cost is summed afterwards in knot order, so the result does not depend on the thread
// count.
//
// The knots' work space (Scratch: e.g. the rigid-body algorithms' intermediate quantities) is
// not kept per knot but once per thread: the problem lends each knot the scratch of the thread
// that evaluates it, so the per-knot data hold only what later passes read and a thread works on
// one cache-resident copy of the rest.
#include <memory>
#include <vector>

#include "quadmpc/solver/action.hpp"

namespace quadmpc::solver {

class ShootingProblem {
 public:
  using ModelPtr = std::shared_ptr<const ActionModelAbstract>;
  using DataPtr = std::shared_ptr<ActionDataAbstract>;

  // Throws when dimensions disagree (x0 size, state sizes between knots).
  ShootingProblem(Eigen::VectorXd x0, std::vector<ModelPtr> running, ModelPtr terminal);

  int T() const { return static_cast<int>(running_.size()); }
  const Eigen::VectorXd& x0() const { return x0_; }
  void setX0(ConstVectorRef x0);  // in place

  double calc(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us);
  double calcDiff(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us);
  // Values and derivatives in one pass (uses the models' fused calcAndDiff).
  double calcAndDiff(const std::vector<Eigen::VectorXd>& xs,
                     const std::vector<Eigen::VectorXd>& us);
  // Sequential forward simulation from x0 under us; xs must be sized T+1.
  void rollout(const std::vector<Eigen::VectorXd>& us, std::vector<Eigen::VectorXd>& xs);

  // Swap a knot's model. The first form creates the data (allocates: set-up only); the second
  // takes data created beforehand by model->createData(), so it is allocation-free.
  void setRunningModel(int k, ModelPtr model);
  void setRunningModel(int k, ModelPtr model, DataPtr data);
  void setTerminalModel(ModelPtr model);
  void setTerminalModel(ModelPtr model, DataPtr data);

  const ActionModelAbstract& runningModel(int k) const { return *running_[index(k)]; }
  ActionDataAbstract& runningData(int k) const { return *running_data_[index(k)]; }
  const ActionModelAbstract& terminalModel() const { return *terminal_; }
  ActionDataAbstract& terminalData() const { return *terminal_data_; }
  const StateAbstract& state() const { return terminal_->state(); }
  int nx() const { return state().nx(); }
  int ndx() const { return state().ndx(); }
  int nuMax() const;

  // Threads used by calc/calcDiff (≥ 1). 1 runs without an OpenMP region at all. Allocates the
  // threads' scratch the first time a count is used.
  void setThreads(int threads);
  int threads() const { return threads_; }

  // Whether calcDiff forms every knot's dense Fx, Fu also where factors describe them
  // (ActionDataAbstract::dense_transitions); on by default, kept for knots swapped in later.
  void setDenseTransitions(bool dense);
  bool denseTransitions() const { return dense_transitions_; }

 private:
  enum class Pass { kCalc, kCalcDiff, kBoth };
  double evaluate(const std::vector<Eigen::VectorXd>& xs, const std::vector<Eigen::VectorXd>& us,
                  Pass pass);
  std::size_t index(int k) const;
  void checkTrajectory(const std::vector<Eigen::VectorXd>& xs,
                       const std::vector<Eigen::VectorXd>& us) const;
  void checkModel(const ModelPtr& model) const;
  // Reserves model's entries in every thread's scratch and lends data the first one.
  void adopt(const ActionModelAbstract& model, ActionDataAbstract& data);

  Eigen::VectorXd x0_;
  std::vector<ModelPtr> running_;
  std::vector<DataPtr> running_data_;
  ModelPtr terminal_;
  DataPtr terminal_data_;
  int threads_ = 1;
  bool dense_transitions_ = true;
  std::vector<std::unique_ptr<Scratch>> scratch_;  // one per thread (at least threads_)
};

}  // namespace quadmpc::solver
