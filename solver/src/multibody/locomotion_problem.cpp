#include "quadmpc/solver/multibody/locomotion_problem.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/kinematics.hpp"
#include "quadmpc/solver/multibody/residual_contact.hpp"

namespace quadmpc::solver {
namespace {

using dynamics::Vector3;

Eigen::Vector2d rotate(double yaw, double x, double y) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * x - s * y, s * x + c * y};
}

bool inStance(StanceMask mask, int foot) {
  return (mask >> foot) & 1U;
}

template <typename Residual>
Residual& residualOf(CostSum& costs, int term) {
  return static_cast<Residual&>(costs.term(term).cost->residual());
}

}  // namespace

LocomotionProblem::LocomotionProblem(std::shared_ptr<const dynamics::Model> model,
                                     const Eigen::VectorXd& x_nominal,
                                     const LocomotionSettings& settings)
    : model_(std::move(model)),
      state_(std::make_shared<StateMultibody>(model_)),
      settings_(settings),
      x_nominal_(x_nominal),
      pin_(*model_),
      xref_(x_nominal) {
  if (settings.knots < 1) throw std::invalid_argument("LocomotionProblem: knots must be >= 1");
  if (!(settings.dt > 0.0)) throw std::invalid_argument("LocomotionProblem: dt must be > 0");
  if (x_nominal.size() != state_->nx()) {
    throw std::invalid_argument("LocomotionProblem: nominal state has the wrong size");
  }
  for (int f = 0; f < 4; ++f) foot_frames_[f] = model_->frameId(settings.feet[f]);
  weight_ = dynamics::totalMass(*model_) * -model_->gravity.z();

  // Feet under the hips in the base frame (nominal posture).
  dynamics::forwardKinematics(*model_, pin_, x_nominal.head(state_->nq()));
  const auto& oMb = pin_.oMi[0];
  for (int f = 0; f < 4; ++f) {
    const Vector3 p = dynamics::updateFramePlacement(*model_, pin_, foot_frames_[f]).p;
    foot_offsets_[f] = oMb.R.transpose() * (p - oMb.p);
    nominal_body_height_ -= (p.z() - settings.foot_radius) / 4.0;  // minus the ground's height
  }
  nominal_body_height_ += oMb.p.z();

  std::vector<ShootingProblem::ModelPtr> running;
  Eigen::VectorXd effort = model_->effort_limit;
  const bool bounded = settings.torque_bounds && effort.allFinite();
  for (int k = 0; k < settings.knots; ++k) {
    KnotTerms terms{};
    auto costs = makeCosts(terms, false);
    dynamics::ContactSet contacts;
    contacts.frame = dynamics::ReferenceFrame::LocalWorldAligned;
    contacts.kp = settings.baumgarte_kp;
    contacts.kd = settings.baumgarte_kd;
    auto knot =
        std::make_shared<DifferentialActionModelContactFwdDynamics>(state_, costs, contacts);
    auto integrated = std::make_shared<IntegratedActionModelEuler>(knot, settings.dt);
    if (bounded) integrated->setControlBounds(-effort, effort);
    knots_.push_back(knot);
    integrated_.push_back(integrated);
    terms_.push_back(terms);
    running.push_back(integrated);
  }
  // Holding torques of the nominal posture for every stance combination: the control
  // regularization pulls toward them rather than toward zero, so that the torque cost does not
  // trade base height for smaller torques (a robot regularized toward zero torque sags).
  {
    auto& probe = *knots_.front();
    const dynamics::ContactSet saved = probe.contacts();
    for (int mask = 0; mask < 16; ++mask) {
      probe.contacts().count = 0;
      for (int f = 0; f < 4; ++f) {
        if (inStance(static_cast<StanceMask>(mask), f)) {
          dynamics::forwardKinematics(*model_, pin_, x_nominal.head(state_->nq()));
          probe.contacts().add(foot_frames_[f],
                               dynamics::updateFramePlacement(*model_, pin_, foot_frames_[f]).p);
        }
      }
      holding_[mask] = probe.quasiStatic(x_nominal);
    }
    probe.contacts() = saved;
  }
  auto terminal_costs = makeCosts(terminal_terms_, true);
  dynamics::ContactSet none;
  terminal_ =
      std::make_shared<DifferentialActionModelContactFwdDynamics>(state_, terminal_costs, none);
  problem_ = std::make_shared<ShootingProblem>(
      x_nominal, running, std::make_shared<IntegratedActionModelEuler>(terminal_, 0.0));
  targets_.resize(static_cast<std::size_t>(settings.knots));
  swing_ground_.resize(static_cast<std::size_t>(settings.knots));
}

void LocomotionProblem::setFriction(double mu) {
  if (!(mu > 0.0)) throw std::invalid_argument("LocomotionProblem::setFriction: mu must be > 0");
  settings_.mu = mu;
  for (std::size_t k = 0; k < knots_.size(); ++k) {
    for (int f = 0; f < 4; ++f) {
      residualOf<ResidualContactFrictionCone>(knots_[k]->costs(), terms_[k].cone[f])
          .setFriction(mu);
    }
  }
}

std::shared_ptr<CostSum> LocomotionProblem::makeCosts(KnotTerms& t, bool terminal) {
  const int nu = model_->nj();
  const int nj = nu;
  auto costs = std::make_shared<CostSum>(state_, nu);
  // Base xy is left to the velocity task; height, roll and pitch, the posture and the velocities
  // are regularized.
  Eigen::VectorXd w(state_->ndx());
  if (settings_.state_weights.size() == 0) {
    w << 0.0, 0.0, 10.0, 10.0, 10.0, 1.0, Eigen::VectorXd::Constant(nj, 1.0),
        Eigen::VectorXd::Constant(6, 1.0), Eigen::VectorXd::Constant(nj, 0.1);
  } else if (settings_.state_weights.size() == state_->ndx()) {
    w = settings_.state_weights;
  } else {
    throw std::invalid_argument("LocomotionProblem: state_weights must have ndx entries");
  }
  t.state = costs->addTerm(
      "state",
      std::make_shared<CostModelResidual>(std::make_shared<ResidualState>(state_, x_nominal_, nu),
                                          std::make_shared<ActivationWeightedQuad>(w)),
      terminal ? settings_.terminal_scale * settings_.w_state : settings_.w_state);
  Eigen::Matrix<double, 6, 1> zero6 = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::VectorXd wv(6);
  wv << 1.0, 1.0, 0.1, 0.1, 0.1, 1.0;
  t.base_velocity = costs->addTerm(
      "base_velocity",
      std::make_shared<CostModelResidual>(std::make_shared<ResidualBaseVelocity>(state_, zero6, nu),
                                          std::make_shared<ActivationWeightedQuad>(wv)),
      settings_.w_base_velocity, settings_.w_base_velocity > 0.0);
  t.joint_limits = costs->addConstraint(
      "joint_limits", std::make_shared<ResidualJointPosition>(state_, nu),
      ConstraintSet::box(model_->lower_position_limit, model_->upper_position_limit),
      1.0 / settings_.w_joint_limits);
  if (terminal) {
    t.control = -1;
    t.swing.fill(-1);
    t.force.fill(-1);
    t.cone.fill(-1);
    return costs;
  }
  t.control = costs->addTerm("control",
                             std::make_shared<CostModelResidual>(std::make_shared<ResidualControl>(
                                 state_, Eigen::VectorXd::Zero(nu))),
                             settings_.w_control);
  if (settings_.torque_limits && model_->effort_limit.allFinite()) {
    t.torque_limits = costs->addConstraint(
        "torque_limits", std::make_shared<ResidualControl>(state_, Eigen::VectorXd::Zero(nu)),
        ConstraintSet::box(-model_->effort_limit, model_->effort_limit),
        1.0 / settings_.w_torque_limits);
  }
  if (settings_.velocity_limits) {
    t.velocity_limits =
        costs->addConstraint("velocity_limits", std::make_shared<ResidualJointVelocity>(state_, nu),
                             ConstraintSet::box(-model_->velocity_limit, model_->velocity_limit),
                             1.0 / settings_.w_velocity_limits);
  }
  for (int f = 0; f < 4; ++f) {
    const std::string& name = settings_.feet[f];
    t.swing[f] = costs->addTerm(
        "swing_" + name,
        std::make_shared<CostModelResidual>(std::make_shared<ResidualFrameTranslation>(
            state_, foot_frames_[f], Vector3::Zero(), nu)),
        settings_.w_swing, false);
    t.force[f] =
        costs->addTerm("force_" + name,
                       std::make_shared<CostModelResidual>(std::make_shared<ResidualContactForce>(
                           state_, foot_frames_[f], Vector3::Zero(), nu)),
                       settings_.w_force, false);
    auto cone = std::make_shared<ResidualContactFrictionCone>(state_, foot_frames_[f], settings_.mu,
                                                              settings_.cone_facets, nu);
    // The last row is −λz: at most −f_min.
    Eigen::VectorXd upper = cone->upperBound();
    upper[upper.size() - 1] = -settings_.min_normal_force;
    t.cone[f] =
        costs->addConstraint("cone_" + name, cone, ConstraintSet::box(cone->lowerBound(), upper),
                             1.0 / settings_.w_cone, false);
    if (settings_.swing_clearance) {
      // Only the height row binds (its lower bound is set per knot in update()).
      const double inf = std::numeric_limits<double>::infinity();
      t.clearance[f] = costs->addConstraint(
          "clearance_" + name,
          std::make_shared<ResidualFrameTranslation>(state_, foot_frames_[f], Vector3::Zero(), nu),
          ConstraintSet::box(Eigen::Vector3d::Constant(-inf), Eigen::Vector3d::Constant(inf)),
          1.0 / settings_.w_swing_clearance, false);
    }
  }
  return costs;
}

void LocomotionProblem::fitGroundPlane() {
  // Least squares z = a + b·x + c·y through the four last stance points; a flat plane at their
  // mean height when they are (nearly) collinear, as when only one pair has stood yet.
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  double mean = 0.0;
  for (const Vector3& p : last_stance_) {
    const Eigen::Vector3d row(1.0, p.x(), p.y());
    A.noalias() += row * row.transpose();
    rhs += row * p.z();
    mean += 0.25 * p.z();
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
  const double spread = A.trace();
  if (ldlt.info() == Eigen::Success && std::abs(ldlt.vectorD().minCoeff()) > 1e-6 * spread) {
    ground_plane_ = ldlt.solve(rhs);
  } else {
    ground_plane_ << mean, 0.0, 0.0;
  }
}

double LocomotionProblem::footholdHeight(int foot, const Eigen::Vector2d& xy) const {
  const auto plane = [&](double x, double y) {
    return ground_plane_[0] + ground_plane_[1] * x + ground_plane_[2] * y;
  };
  const Vector3& last = last_stance_[foot];
  const double fall = plane(xy.x(), xy.y()) - plane(last.x(), last.y());
  return last.z() + std::min(0.0, fall);
}

void LocomotionProblem::setKnotDt(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("LocomotionProblem: dt must be > 0");
  settings_.dt = dt;
  for (auto& knot : integrated_) knot->setDt(dt);
}

void LocomotionProblem::update(const Eigen::VectorXd& x0, std::span<const StanceMask> stance,
                               const LocomotionCommand& cmd) {
  const int T = settings_.knots;
  const int nq = state_->nq();
  if (static_cast<int>(stance.size()) != T) {
    throw std::invalid_argument("LocomotionProblem: one stance mask per running knot");
  }
  problem_->setX0(x0);

  // Where the feet are now, and the ground height under the feet in stance at the first knot.
  dynamics::forwardKinematics(*model_, pin_, x0.head(nq));
  std::array<Vector3, 4> start;
  double ground = 0.0;
  int grounded = 0;
  for (int f = 0; f < 4; ++f) {
    start[f] = dynamics::updateFramePlacement(*model_, pin_, foot_frames_[f]).p;
    if (inStance(stance[0], f)) {
      ground += start[f].z();
      ++grounded;
    }
  }
  // Each foot's last stance position, and the plane through the four.
  for (int f = 0; f < 4; ++f)
    if (!have_last_stance_ || inStance(stance[0], f)) last_stance_[f] = start[f];
  have_last_stance_ = true;
  fitGroundPlane();
  // `ground` is the height of a standing foot's frame; the terrain lies foot_radius below. With
  // no foot down (a flight phase) the feet's last stance heights stand in.
  if (grounded == 0) {
    for (int f = 0; f < 4; ++f) ground += last_stance_[f].z();
    grounded = 4;
  }
  ground /= grounded;

  // The commanded base path: heading-frame velocity integrated from x0 (knot k at time k·dt).
  const double dt = settings_.dt;
  const double yaw0 = dynamics::yawOf(Eigen::Quaterniond(x0[6], x0[3], x0[4], x0[5]));
  auto base_yaw = [&](int k) { return yaw0 + cmd.yaw_rate * dt * k; };
  auto base_xy = [&](int k) {
    Eigen::Vector2d p = x0.head<2>();
    for (int i = 0; i < k; ++i) p += rotate(base_yaw(i), cmd.vx, cmd.vy) * dt;
    return p;
  };

  const double body_height = cmd.body_height >= 0.0 ? cmd.body_height : nominal_body_height_;
  const double step_height = cmd.step_height >= 0.0 ? cmd.step_height : 0.2 * body_height;

  // Swing arcs: from lift-off toward the foothold under the hip at touchdown, shifted by half the
  // travel during the following stance (Raibert's heuristic).
  for (int f = 0; f < 4; ++f) {
    Vector3 from = start[f];
    bool first_swing = true;
    int k = 0;
    while (k < T) {
      if (inStance(stance[k], f)) {
        ++k;
        continue;
      }
      const int k0 = k;
      while (k < T && !inStance(stance[k], f)) ++k;
      const int k1 = k;  // touchdown knot (T when the horizon ends mid-swing)
      int k2 = k1;
      while (k2 < T && inStance(stance[k2], f)) ++k2;
      const double stance_time = (k2 > k1 ? k2 - k1 : k1 - k0) * dt;
      const double yaw = base_yaw(k1);
      const Eigen::Vector2d hip =
          base_xy(k1) + rotate(yaw, foot_offsets_[f].x(), foot_offsets_[f].y());
      const Eigen::Vector2d shift = rotate(yaw, cmd.vx, cmd.vy) * (0.5 * stance_time);
      Vector3 to(hip.x() + shift.x(), hip.y() + shift.y(), 0.0);
      if (first_swing && (cmd.next_foothold_given >> f & 1U) != 0) {
        to.head<2>() = cmd.next_foothold[f];
      }
      to.z() = footholdHeight(f, to.head<2>());
      first_swing = false;
      for (int i = k0; i < k1; ++i) {
        const double s = static_cast<double>(i - k0 + 1) / (k1 - k0);
        // Up first, then across: the horizontal travel follows a minimum-jerk blend (slow at
        // lift-off and touchdown) under a parabolic lift, so the foot has risen most of its
        // apex before it moves far. Linear in both, a q12 foot lifting 4 cm behind a 5.7 cm
        // step was at 5.1 cm when it met the riser and stubbed.
        const double across = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
        Vector3 p = (1.0 - across) * from + across * to;
        const double ground_line = (1.0 - s) * from.z() + s * to.z();
        p.z() = ground_line + 4.0 * step_height * s * (1.0 - s);
        targets_[i][f] = p;
        // The lift-off knot's state ends the stance before it: where the contact left the foot
        // (a fraction of a millimetre below its standing height after the contact's drift), not
        // something this knot can change. No bound there.
        swing_ground_[i][f] = i == k0 ? -std::numeric_limits<double>::infinity() : ground_line;
      }
      from = to;
    }
    // Stance knots keep the foot where it landed: store it as the contact reference.
    Vector3 held = start[f];
    for (int i = 0; i < T; ++i) {
      if (inStance(stance[i], f)) {
        targets_[i][f] = held;
      } else if (i + 1 < T && inStance(stance[i + 1], f)) {
        held = targets_[i][f];
      }
    }
  }

  for (int k = 0; k <= T; ++k) {
    const bool terminal = k == T;
    auto& model = terminal ? *terminal_ : *knots_[k];
    const KnotTerms& t = terminal ? terminal_terms_ : terms_[k];
    CostSum& costs = model.costs();
    // Base reference: commanded path, height and heading, level, moving with the command.
    const double yaw = base_yaw(k);
    const Eigen::Vector2d xy = base_xy(k);
    xref_ = x_nominal_;
    xref_[0] = xy.x();
    xref_[1] = xy.y();
    xref_[2] = ground - settings_.foot_radius + body_height;
    xref_.segment<4>(3) << 0.0, 0.0, std::sin(0.5 * yaw), std::cos(0.5 * yaw);
    xref_.segment<6>(nq) << cmd.vx, cmd.vy, 0.0, 0.0, 0.0, cmd.yaw_rate;
    residualOf<ResidualState>(costs, t.state).setReference(xref_);
    residualOf<ResidualBaseVelocity>(costs, t.base_velocity).setReference(xref_.segment<6>(nq));
    if (terminal) break;

    residualOf<ResidualControl>(costs, t.control).setReference(holding_[stance[k] & 15U]);
    dynamics::ContactSet& contacts = model.contacts();
    contacts.count = 0;
    int n_stance = 0;
    for (int f = 0; f < 4; ++f) n_stance += inStance(stance[k], f) ? 1 : 0;
    for (int f = 0; f < 4; ++f) {
      const bool st = inStance(stance[k], f);
      if (st) contacts.add(foot_frames_[f], targets_[k][f]);
      costs.term(t.swing[f]).active = !st;
      costs.term(t.force[f]).active = st;
      costs.term(t.cone[f]).active = st;
      if (!st) residualOf<ResidualFrameTranslation>(costs, t.swing[f]).setReference(targets_[k][f]);
      if (t.clearance[f] >= 0) {
        const bool bounded = !st && std::isfinite(swing_ground_[k][f]);
        costs.term(t.clearance[f]).active = bounded;
        if (bounded) {
          costs.constraintActivation(t.clearance[f])
              .set()
              .setRowBounds(2, swing_ground_[k][f], std::numeric_limits<double>::infinity());
        }
      }
      if (st) {
        residualOf<ResidualContactForce>(costs, t.force[f])
            .setReference(Vector3(0.0, 0.0, weight_ / n_stance));
      }
    }
  }
  terminal_->contacts() = knots_[T - 1]->contacts();
}

void LocomotionProblem::standingGuess(const Eigen::VectorXd& x0, std::vector<Eigen::VectorXd>& xs,
                                      std::vector<Eigen::VectorXd>& us) const {
  xs.assign(static_cast<std::size_t>(settings_.knots + 1), x0);
  us.clear();
  for (const auto& knot : knots_) us.push_back(knot->quasiStatic(x0));
}

}  // namespace quadmpc::solver
