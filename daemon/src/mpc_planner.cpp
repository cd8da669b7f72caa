#include "quadmpc/daemon/mpc_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/solver/constraint_report.hpp"

namespace quadmpc::daemon {
namespace {

// Gaits whose period and duty factor follow the config and the commands.
bool twoBeat(GaitType type) {
  return type == GaitType::Trot || type == GaitType::Pace || type == GaitType::Bound;
}

RateLimits rateLimits(const DaemonConfig& config) {
  RateLimits r;
  r.max_velocity = {config.commands.max_forward_speed, config.commands.max_lateral_speed,
                    config.commands.max_yaw_rate};
  return r;  // accelerations: RateLimits' defaults (1 m/s², 3 rad/s²)
}

std::array<Gait, kNumGaitTypes> gaitTable(const GaitDefaults& defaults) {
  std::array<Gait, kNumGaitTypes> table;
  for (int i = 0; i < kNumGaitTypes; ++i) {
    table[i] = defaultGait(static_cast<GaitType>(i));
    // The two-beat gaits take the config's (and the commands') step period and duty factor;
    // the walk and the pronk their own (gaits.walk, gaits.pronk: the walk's four beats would
    // leave it on two feet at the trot's 0.5-0.6 duty factor).
    const auto type = static_cast<GaitType>(i);
    if (twoBeat(type)) {
      table[i].period_s = defaults.step_period;
      table[i].duty = defaults.duty_factor;
    } else if (type != GaitType::Stand) {
      table[i].period_s = defaults.period[i];
      table[i].duty = defaults.duty[i];
    }
  }
  return table;
}

bool finite(const Policy& p) {
  for (int k = 0; k < p.n; ++k) {
    if (!p.us[k].allFinite() || !p.Ks[k].allFinite() || !p.xs[k].allFinite()) return false;
  }
  return p.xs[p.n].allFinite();
}

}  // namespace

double horizonKnotDt(double solver_dt, int knots, double period_s) {
  const double cover = knots > 0 ? period_s / knots : solver_dt;
  return std::max(solver_dt, std::min(cover, kMaxKnotDt));
}

solver::LocomotionSettings locomotionSettings(const DaemonConfig& config, int nj) {
  const SolverConfig& s = config.solver;
  const SolverWeights& w = s.weights;
  solver::LocomotionSettings out;
  for (int f = 0; f < kNumFeet; ++f) out.feet[f] = config.robot.feet[f];
  out.knots = s.knots;
  out.dt = s.dt;
  out.mu = s.friction_coefficient;
  out.foot_radius = config.robot.foot_radius;
  // Tangent directions: base x, y (left to the velocity task), z, roll, pitch, yaw; joints;
  // base linear and angular velocity; joint velocities.
  out.state_weights.resize(2 * (6 + nj));
  out.state_weights << 0.0, 0.0, w.base_position, w.base_orientation, w.base_orientation,
      w.base_orientation, Eigen::VectorXd::Constant(nj, w.joint_position),
      Eigen::VectorXd::Constant(3, w.base_linear_velocity),
      Eigen::VectorXd::Constant(3, w.base_angular_velocity),
      Eigen::VectorXd::Constant(nj, w.joint_velocity);
  out.w_state = 1.0;
  out.terminal_scale = w.terminal_scale;
  out.w_base_velocity = 0.0;  // the state term already tracks the commanded base velocity
  out.w_control = w.torque;
  out.w_force = w.contact_force;
  out.w_swing = w.swing_foot;
  out.w_cone = w.friction_cone;
  // Box-FDDP clamps the torques to the model's bounds; the other methods ignore them.
  out.torque_bounds = true;
  const SolverConstraintConfig& k = s.constraints;
  out.cone_facets = k.cone_facets;
  out.min_normal_force = k.min_normal_force;
  out.torque_limits = k.torque_limits;
  out.velocity_limits = k.velocity_limits;
  out.swing_clearance = k.swing_clearance;
  return out;
}

FootholdConfig footholdConfig(const DaemonConfig& config, const dynamics::Model& model) {
  const Eigen::VectorXd x = standingState(config, model);
  dynamics::Data data(model);
  dynamics::forwardKinematics(model, data, x.head(model.nq));
  FootholdConfig out;
  for (int f = 0; f < kNumFeet; ++f) {
    const int id = model.frameId(config.robot.feet[f]);
    // The standing pose has a level, unrotated base: world offsets are base-frame offsets.
    out.hip_offset[f] = (dynamics::updateFramePlacement(model, data, id).p - x.head<3>()).head<2>();
  }
  out.base_height = config.gaits.body_height;
  out.capture_gain = config.gaits.capture_gain;
  out.max_step_m = config.gaits.max_step;
  return out;
}

MpcPlanner::MpcPlanner(std::shared_ptr<const dynamics::Model> model, const DaemonConfig& config)
    : model_(std::move(model)),
      knots_(config.solver.knots),
      dt_(config.solver.dt),
      knot_dt_(config.solver.dt),
      iterations_(config.solver.iterations),
      default_gait_(gaitFromString(config.gaits.gait).value_or(GaitType::Trot)),
      gaits_(gaitTable(config.gaits)),
      scheduler_(gaits_),
      limiter_(rateLimits(config)),
      footholds_(footholdConfig(config, *model_)),
      max_speed_(config.gaits.max_speed),
      step_height_scale_(config.gaits.step_height_scale),
      trim_gain_(config.gaits.velocity_trim_gain),
      trim_limit_(config.gaits.velocity_trim_limit),
      x0_(model_->nq + model_->nv) {
  if (knots_ < 1 || knots_ > kMaxKnots) {
    throw std::invalid_argument("solver.knots must be in [1, " + std::to_string(kMaxKnots) + "]");
  }
  if (model_->nq != kNq || model_->nv != kNv) {
    throw std::invalid_argument("MpcPlanner: the model is not a 12-joint floating-base robot");
  }
  const Eigen::VectorXd x_nominal = standingState(config, *model_);
  problem_ = std::make_unique<solver::LocomotionProblem>(model_, x_nominal,
                                                         locomotionSettings(config, model_->nj()));
  problem_->problem()->setThreads(config.solver.threads);
  switch (config.solver.method) {
    case SolverMethod::kFddp:
      solver_ = std::make_unique<solver::SolverFDDP>(problem_->problem());
      break;
    case SolverMethod::kBoxFddp:
      solver_ = std::make_unique<solver::SolverBoxFDDP>(problem_->problem());
      break;
    case SolverMethod::kProxDdp: {
      auto prox = std::make_unique<solver::SolverProxDDP>(problem_->problem());
      const ProxDdpConfig& pc = config.solver.proxddp;
      prox->mu_init = pc.mu_init;
      prox->mu_min = pc.mu_min;
      prox->mu_update_factor = pc.mu_update_factor;
      prox->primal_tolerance = pc.primal_tolerance;
      prox->dual_tolerance = pc.dual_tolerance;
      prox->update_multipliers_at_exit = pc.update_multipliers_at_exit;
      prox->multiplier_limit = pc.multiplier_limit;
      prox->multiplier_step = pc.multiplier_step;
      prox->resetMultipliers();
      proxddp_ = prox.get();
      solver_ = std::move(prox);
      break;
    }
  }
  switch (config.solver.parallel_riccati) {
    case ParallelRiccatiSetting::kAuto:
      solver_->parallel_riccati = solver::ParallelRiccati::kAuto;
      break;
    case ParallelRiccatiSetting::kOn:
      solver_->parallel_riccati = solver::ParallelRiccati::kOn;
      break;
    case ParallelRiccatiSetting::kOff:
      solver_->parallel_riccati = solver::ParallelRiccati::kOff;
      break;
  }
  shifter_ = std::make_unique<solver::SolutionShifter>(problem_->state());
  const int nx = model_->nq + model_->nv, ndx = 2 * model_->nv, nu = model_->nj();
  previous_ = solver::TimedSolution(knots_, nx, ndx, nu);
  shifted_ = solver::TimedSolution(knots_, nx, ndx, nu);
  previous_.dts.assign(static_cast<std::size_t>(knots_), dt_);
  shifted_.dts.assign(static_cast<std::size_t>(knots_), dt_);
}

void MpcPlanner::resetMultipliers() {
  proxddp_->resetMultipliers();
  multiplier_shift_carry_ = 0.0;
  multiplier_shift_total_ = 0;
}

void MpcPlanner::reset() {
  have_previous_ = false;
  stuck_.reset();
  problem_->resetGround();
  scheduler_ = GaitScheduler(gaits_);
  limiter_.reset();
  trim_.setZero();
}

Eigen::Vector3d MpcPlanner::trimmedCommand(const Eigen::Vector3d& command, bool locomoting,
                                           double elapsed) {
  if (!locomoting || trim_gain_ <= 0.0) {
    trim_.setZero();
    return command;
  }
  // The estimated velocity in the heading frame (v's linear part is in the base frame).
  const Eigen::Quaterniond orientation(x0_[6], x0_[3], x0_[4], x0_[5]);
  const double yaw = dynamics::yawOf(orientation);
  const Eigen::Vector3d world = orientation * x0_.segment<3>(kNq);
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d heading(c * world.x() + s * world.y(), -s * world.x() + c * world.y());
  trim_ += trim_gain_ * elapsed * (command.head<2>() - heading);
  // Bounded by the command's own size, so that a robot held in place cannot wind it up into a
  // lunge, and a zero command has no trim at all.
  const double bound = trim_limit_ * command.head<2>().norm();
  for (int i = 0; i < 2; ++i) trim_[i] = std::clamp(trim_[i], -bound, bound);
  return {command.x() + trim_.x(), command.y() + trim_.y(), command.z()};
}

GaitType MpcPlanner::wantedGait(const EstimateSnapshot& estimate,
                                const dds::CommandSnapshot& command) const {
  if (static_cast<SafetyState>(estimate.safety_state) != SafetyState::Locomote)
    return GaitType::Stand;
  if (command.gait.mode != dds::Mode::kLocomote) return GaitType::Stand;
  const auto g = static_cast<GaitType>(command.gait.gait);
  return g == GaitType::Stand ? default_gait_ : g;
}

void MpcPlanner::applyCommandedTiming(GaitType gait, const dds::GaitParameters& params) {
  // The command filter has already bounded these (commands: limits) and replaced unset ones
  // with the configured defaults.
  // Retiming to the timing in force is a no-op (and cancels a pending change).
  if (twoBeat(gait)) scheduler_.retime(gait, params.step_period, params.duty_factor);
}

void MpcPlanner::planFootholds(const Eigen::Vector3d& velocity_cmd,
                               solver::LocomotionCommand& lc) const {
  lc.next_foothold_given = 0;
  const Eigen::Quaterniond orientation(x0_[6], x0_[3], x0_[4], x0_[5]);  // q stores x, y, z, w
  const double yaw = dynamics::yawOf(orientation);
  const double c = std::cos(yaw), s = std::sin(yaw);
  FootholdInput in;
  in.base_position = x0_.head<3>();
  in.base_yaw = yaw;
  in.velocity = orientation * x0_.segment<3>(kNq);  // v's linear part is in the base frame
  in.velocity_cmd = {c * velocity_cmd.x() - s * velocity_cmd.y(),
                     s * velocity_cmd.x() + c * velocity_cmd.y(), 0.0};
  in.yaw_rate_cmd = velocity_cmd.z();
  for (int f = 0; f < kNumFeet; ++f) {
    int k0 = 0;
    while (k0 < knots_ && inContact(schedule_[k0], f)) ++k0;  // the next swing starts at k0,
    if (k0 == knots_) continue;                               // (none in the horizon)
    int k1 = k0;
    while (k1 < knots_ && !inContact(schedule_[k1], f)) ++k1;  // lands at k1
    int k2 = k1;
    while (k2 < knots_ && inContact(schedule_[k2], f)) ++k2;  // and lifts off again at k2
    in.time_to_touchdown = k1 * knot_dt_;
    // The stance the horizon sees (the swing's length when it ends before the stance starts),
    // as the locomotion problem's own heuristic takes it for the later touchdowns: with the
    // gait's full stance time instead, the early plans of a foot's next step put it further
    // forward and the robot trots ~8 % faster than commanded (quadmpc-lockstep trot).
    in.stance_duration = (k2 > k1 ? k2 - k1 : k1 - k0) * knot_dt_;
    lc.next_foothold[f] = footholds_.foothold(f, in).head<2>();
    lc.next_foothold_given |= static_cast<solver::StanceMask>(1U << f);
  }
}

bool MpcPlanner::plan(const EstimateSnapshot& estimate, const dds::CommandSnapshot& command,
                      Policy& out) {
  const auto started = std::chrono::steady_clock::now();
  if (!estimate.q.allFinite() || !estimate.v.allFinite()) {
    // Nothing sensible can be planned from a broken estimate; the control thread damps on its
    // own NaN check, and the next good estimate starts cold.
    out.n = 0;
    stats_.finite = false;
    stats_.gains_valid = false;
    have_previous_ = false;
    return false;
  }
  const std::int64_t t_ns = estimate.t_ns;
  const double elapsed = last_t_ns_ > 0 && t_ns > last_t_ns_ ? (t_ns - last_t_ns_) * 1e-9 : 0.0;
  last_t_ns_ = t_ns;

  // Contact schedule over the horizon.
  const GaitType gait = wantedGait(estimate, command);
  applyCommandedTiming(gait, command.gait);
  scheduler_.request(gait);
  scheduler_.advance(elapsed);
  const GaitType executed = scheduler_.gait();
  const double knot_dt = executed == GaitType::Stand
                             ? dt_  // standing has no cycle to cover
                             : horizonKnotDt(dt_, knots_, scheduler_.gaitTable(executed).period_s);
  const bool respaced = knot_dt != knot_dt_;
  if (respaced) {
    // The warm start is re-sampled onto the new spacing by the shifter (it interpolates on time).
    knot_dt_ = knot_dt;
    problem_->setKnotDt(knot_dt_);
  }
  std::fill(shifted_.dts.begin(), shifted_.dts.end(), knot_dt_);
  scheduler_.contactSchedule(knot_dt_, knots_, schedule_.data());
  for (int k = 0; k < knots_; ++k) stance_[k] = schedule_[k];

  // Velocity command: zero unless locomoting, limited in rate.
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  if (gait != GaitType::Stand) {
    const dds::Velocity v = command.velocity_at(t_ns);
    // The gait's own top speed (a walk's is below the trot's): the command filter only knows
    // commands.max_forward_speed.
    const double top = max_speed_[static_cast<int>(gait)];
    target = {std::clamp(v.vx, -top, top), v.vy, v.yaw_rate};
  }
  const Eigen::Vector3d& limited = limiter_.step(target, elapsed);

  x0_.head(kNq) = estimate.q;
  x0_.tail(kNv) = estimate.v;
  const Eigen::Vector3d vcmd = trimmedCommand(limited, gait != GaitType::Stand, elapsed);

  solver::LocomotionCommand lc;
  lc.vx = vcmd.x();
  lc.vy = vcmd.y();
  lc.yaw_rate = vcmd.z();
  lc.body_height = command.gait.body_height;
  lc.step_height =
      command.gait.step_height * step_height_scale_[static_cast<int>(scheduler_.gait())];

  planFootholds(vcmd, lc);
  problem_->update(x0_, std::span<const solver::StanceMask>(stance_.data(), knots_), lc);

  // Warm start: the previous solution shifted to now; cold: x0 everywhere, holding torques.
  // Time is kept relative to the first plan so that doubles stay exact to the nanosecond.
  const double t = elapsed + previous_.t0;
  if (have_previous_) {
    // Re-spaced onto a longer horizon, the knots past the old one would roll the old plan's last
    // torques through up to half a horizon of the new gait's contacts, which diverged (gaps of
    // 1e118 at a q12 stand → walk); they hold the last state instead and FDDP closes the gaps.
    shifter_->shift(previous_, t, shifted_, respaced ? nullptr : problem_->problem().get());
    solver::loadGuess(shifted_, *solver_);
    if (proxddp_ != nullptr) {
      // The multipliers move with the knots by whole knots, the fraction carried to the next
      // plan (rounded each time, plans 7.3 ms apart on 10 ms knots would drift a knot in four);
      // μ carries over. Re-spaced knots start them again.
      if (respaced) {
        resetMultipliers();
      } else {
        const double knots = multiplier_shift_carry_ + (t - previous_.t0) / knot_dt_;
        const double whole = std::floor(knots + 1e-9);  // 1e-9: a whole knot's rounding
        multiplier_shift_carry_ = knots - whole;
        proxddp_->shiftMultipliers(static_cast<int>(whole));
        multiplier_shift_total_ += static_cast<long>(whole);
      }
    }
    shifted_.t0 = t;
  } else {
    if (proxddp_ != nullptr) resetMultipliers();
    for (int k = 0; k <= knots_; ++k) solver_->mutableXs()[k] = x0_;
    for (int k = 0; k < knots_; ++k) solver_->mutableUs()[k] = problem_->knot(k).quasiStatic(x0_);
  }
  solver_->solveInPlace(iterations_);

  out.t0_ns = t_ns;
  out.dt = knot_dt_;
  out.n = knots_;
  out.seq = ++stats_.seq;
  for (int k = 0; k < knots_; ++k) {
    out.xs[k] = solver_->xs()[k];
    out.us[k] = solver_->us()[k];
    out.Ks[k] = solver_->K()[k];
    out.contacts[k] = schedule_[k];
  }
  out.xs[knots_] = solver_->xs()[knots_];

  stats_.finite = finite(out);
  stats_.gains_valid = solver_->gainsValid();
  const bool publishable = stats_.finite && stats_.gains_valid;
  stats_.warm = have_previous_;
  stats_.cost = solver_->cost();
  stats_.gap_norm = solver_->gapNorm();
  stats_.iterations = solver_->iterations();
  stats_.constraint_violation =
      proxddp_ != nullptr ? proxddp_->primalInfeasibility()
                          // The knots hold the returned plan's values unless its last line
                          // search failed (then those of its last trial): a report only.
                          : solver::maxConstraintViolation(*problem_->problem());
  stats_.mu = proxddp_ != nullptr ? proxddp_->mu() : 0.0;
  stats_.velocity_command = limited;
  stats_.velocity_trim = trim_;
  stats_.gait = scheduler_.gait();
  if (publishable && !stuck_.drop(stats_.gap_norm)) {
    std::fill(previous_.dts.begin(), previous_.dts.end(), knot_dt_);
    previous_.assign(*solver_, t);
    have_previous_ = true;
  } else if (publishable) {
    // Stuck: publish this plan (it is finite and its gains valid) but start the next cold.
    have_previous_ = false;
    ++stats_.cold_restarts;
  } else {
    out.n = 0;
    have_previous_ = false;
  }
  stats_.solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return publishable;
}

}  // namespace quadmpc::daemon
