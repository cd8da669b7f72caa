#include "quadmpc/solver/shooting_problem.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "thread_team.hpp"

namespace quadmpc::solver {

ShootingProblem::ShootingProblem(Eigen::VectorXd x0, std::vector<ModelPtr> running,
                                 ModelPtr terminal)
    : x0_(std::move(x0)), running_(std::move(running)), terminal_(std::move(terminal)) {
  if (!terminal_) throw std::invalid_argument("ShootingProblem: null terminal model");
  if (x0_.size() != terminal_->state().nx()) {
    throw std::invalid_argument("ShootingProblem: x0 has size " + std::to_string(x0_.size()) +
                                ", the state has nx = " + std::to_string(terminal_->state().nx()));
  }
  scratch_.push_back(std::make_unique<Scratch>());
  running_data_.reserve(running_.size());
  for (const auto& model : running_) {
    checkModel(model);
    running_data_.push_back(model->createData());
    adopt(*model, *running_data_.back());
  }
  terminal_data_ = terminal_->createData();
  adopt(*terminal_, *terminal_data_);
}

void ShootingProblem::adopt(const ActionModelAbstract& model, ActionDataAbstract& data) {
  for (auto& scratch : scratch_) model.reserveScratch(*scratch);
  data.lendScratch(*scratch_.front());
  data.dense_transitions = dense_transitions_;
}

void ShootingProblem::setDenseTransitions(bool dense) {
  dense_transitions_ = dense;
  for (auto& data : running_data_) data->dense_transitions = dense;
  terminal_data_->dense_transitions = dense;
}

void ShootingProblem::checkModel(const ModelPtr& model) const {
  if (!model) throw std::invalid_argument("ShootingProblem: null running model");
  if (model->state().nx() != terminal_->state().nx() ||
      model->state().ndx() != terminal_->state().ndx()) {
    throw std::invalid_argument("ShootingProblem: knots have different state dimensions");
  }
}

std::size_t ShootingProblem::index(int k) const {
  if (k < 0 || k >= T()) throw std::out_of_range("ShootingProblem: knot index out of range");
  return static_cast<std::size_t>(k);
}

void ShootingProblem::setX0(ConstVectorRef x0) {
  if (x0.size() != x0_.size()) throw std::invalid_argument("setX0: wrong size");
  x0_ = x0;
}

int ShootingProblem::nuMax() const {
  int nu = 0;
  for (const auto& m : running_) nu = std::max(nu, m->nu());
  return nu;
}

void ShootingProblem::setThreads(int threads) {
  if (threads < 1) throw std::invalid_argument("setThreads: need at least one thread");
  while (static_cast<int>(scratch_.size()) < threads) {
    auto scratch = std::make_unique<Scratch>();
    for (const auto& model : running_) model->reserveScratch(*scratch);
    terminal_->reserveScratch(*scratch);
    scratch_.push_back(std::move(scratch));
  }
  threads_ = threads;
}

void ShootingProblem::setRunningModel(int k, ModelPtr model) {
  checkModel(model);
  auto data = model->createData();
  setRunningModel(k, std::move(model), std::move(data));
}

void ShootingProblem::setRunningModel(int k, ModelPtr model, DataPtr data) {
  checkModel(model);
  if (!data) throw std::invalid_argument("setRunningModel: null data");
  const std::size_t i = index(k);
  if (running_[i]->nu() != model->nu()) {
    // The solvers size their per-knot buffers by nu at construction.
    throw std::invalid_argument("setRunningModel: the new model has a different nu");
  }
  adopt(*model, *data);
  running_[i] = std::move(model);
  running_data_[i] = std::move(data);
}

void ShootingProblem::setTerminalModel(ModelPtr model) {
  if (!model) throw std::invalid_argument("setTerminalModel: null model");
  auto data = model->createData();
  setTerminalModel(std::move(model), std::move(data));
}

void ShootingProblem::setTerminalModel(ModelPtr model, DataPtr data) {
  if (!model || !data) throw std::invalid_argument("setTerminalModel: null model or data");
  if (model->state().nx() != x0_.size()) {
    throw std::invalid_argument("setTerminalModel: state dimension differs");
  }
  adopt(*model, *data);
  terminal_ = std::move(model);
  terminal_data_ = std::move(data);
}

void ShootingProblem::checkTrajectory(const std::vector<Eigen::VectorXd>& xs,
                                      const std::vector<Eigen::VectorXd>& us) const {
  if (xs.size() != running_.size() + 1 || us.size() != running_.size()) {
    throw std::invalid_argument("ShootingProblem: need T+1 states and T controls");
  }
}

double ShootingProblem::evaluate(const std::vector<Eigen::VectorXd>& xs,
                                 const std::vector<Eigen::VectorXd>& us, Pass pass) {
  checkTrajectory(xs, us);
  const int T = this->T();
  auto knot = [&](int k) {
    const auto i = static_cast<std::size_t>(k);
    const ActionModelAbstract& m = *running_[i];
    ActionDataAbstract& d = *running_data_[i];
    switch (pass) {
      case Pass::kCalc:
        m.calc(d, xs[i], us[i]);
        break;
      case Pass::kCalcDiff:
        m.calcDiff(d, xs[i], us[i]);
        break;
      case Pass::kBoth:
        m.calcAndDiff(d, xs[i], us[i]);
        break;
    }
  };
  if (threads_ == 1) {
    Scratch* scratch = scratch_.front().get();
    for (int k = 0; k < T; ++k) {
      running_data_[static_cast<std::size_t>(k)]->scratch = scratch;
      knot(k);
    }
  } else {
    detail::runTeam(
        threads_, [](int) {},
        [&](int id, int count) {
          // Each thread lends its own scratch to its contiguous share of the knots.
          Scratch* scratch = scratch_[static_cast<std::size_t>(id)].get();
          for (int k = T * id / count; k < T * (id + 1) / count; ++k) {
            running_data_[static_cast<std::size_t>(k)]->scratch = scratch;
            knot(k);
          }
        });
  }
  terminal_data_->scratch = scratch_.front().get();
  const Eigen::VectorXd& xT = xs.back();
  switch (pass) {
    case Pass::kCalc:
      terminal_->calc(*terminal_data_, xT);
      break;
    case Pass::kCalcDiff:
      terminal_->calcDiff(*terminal_data_, xT);
      break;
    case Pass::kBoth:
      terminal_->calcAndDiff(*terminal_data_, xT);
      break;
  }
  // Summed serially in knot order: the same floating-point result for any thread count.
  double cost = 0.0;
  for (const auto& d : running_data_) cost += d->cost;
  return cost + terminal_data_->cost;
}

double ShootingProblem::calc(const std::vector<Eigen::VectorXd>& xs,
                             const std::vector<Eigen::VectorXd>& us) {
  return evaluate(xs, us, Pass::kCalc);
}

double ShootingProblem::calcDiff(const std::vector<Eigen::VectorXd>& xs,
                                 const std::vector<Eigen::VectorXd>& us) {
  return evaluate(xs, us, Pass::kCalcDiff);
}

double ShootingProblem::calcAndDiff(const std::vector<Eigen::VectorXd>& xs,
                                    const std::vector<Eigen::VectorXd>& us) {
  return evaluate(xs, us, Pass::kBoth);
}

void ShootingProblem::rollout(const std::vector<Eigen::VectorXd>& us,
                              std::vector<Eigen::VectorXd>& xs) {
  if (xs.size() != running_.size() + 1 || us.size() != running_.size()) {
    throw std::invalid_argument("rollout: need T+1 states and T controls");
  }
  xs[0] = x0_;
  for (std::size_t i = 0; i < running_.size(); ++i) {
    running_[i]->calc(*running_data_[i], xs[i], us[i]);
    xs[i + 1] = running_data_[i]->xnext;
  }
}

}  // namespace quadmpc::solver
