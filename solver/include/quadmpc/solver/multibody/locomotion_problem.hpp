#pragma once
// The locomotion problem the daemon re-solves: T contact-dynamics knots (symplectic Euler, dt)
// and a terminal knot for a legged robot. All cost terms of every knot are created once; update()
// then fills the knots in place, without allocation, from
//   - the contact schedule (which feet are in stance at each knot),
//   - the commanded base velocity (vx, vy in the heading frame, yaw rate),
//   - body height and step height:
// stance feet become the knot's contacts (with force regularization toward an equal share of the
// weight and a linearized friction cone), swing feet track a swing arc from where they lifted off
// toward a Raibert-style foothold (under the hip at touchdown, plus half the stance-time travel,
// or the caller's foothold for the first touchdown),
// and the base tracks the commanded velocity, height and heading, with state regularization,
// control regularization toward the nominal posture's holding torques for the knot's stance
// feet, joint-limit barriers and torque bounds (for Box-FDDP).
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "quadmpc/solver/integrated_euler.hpp"
#include "quadmpc/solver/multibody/contact_fwd_dynamics.hpp"
#include "quadmpc/solver/shooting_problem.hpp"

namespace quadmpc::solver {

struct LocomotionSettings {
  std::array<std::string, 4> feet;  // frame names: LF, RF, LH, RH
  int knots = 40;
  double dt = 0.01;
  double mu = 0.7;
  int cone_facets = 4;
  double baumgarte_kp = 0.0;
  double baumgarte_kd = 50.0;
  double foot_radius = 0.0;  // height of a foot frame above the ground it stands on
  // Cost weights. The state regularization weighs each tangent direction by
  // w_state · state_weights[i]; an empty state_weights uses the built-in profile (base x, y free,
  // height and attitude stiff, posture, velocities; see makeCosts). The terminal knot's state
  // weight is terminal_scale times the running one.
  Eigen::VectorXd state_weights;
  double terminal_scale = 10.0;
  double w_state = 1e1;
  double w_control = 1e-2;
  double w_swing = 1e6;
  double w_base_velocity = 1e2;  // 0 leaves the base-velocity term out
  double w_force = 1e-3;
  double w_cone = 1e2;
  double w_joint_limits = 1e4;
  bool torque_bounds = true;
  // Constraint terms (CostSum::addConstraint): SolverProxDDP enforces them; other solvers see the
  // penalty ½·w·dist² of their weight w. The friction cone (with the unilateral row
  // λz ≥ min_normal_force) and the joint position limits are always constraint terms, with the
  // weights above, so FDDP sees the penalties it always had. The others are added only when
  // switched on:
  double min_normal_force = 0.0;  // N, on every stance foot
  bool torque_limits = false;     // u ∈ [−effort, effort] (Box-FDDP clamps instead)
  bool velocity_limits = false;   // joint velocities within the URDF's velocity limits
  bool swing_clearance = false;   // a swinging foot stays above the ground the plan assumes
  double w_torque_limits = 1e2;
  double w_velocity_limits = 1e2;
  double w_swing_clearance = 1e4;
};

// One bit per foot (bit i = settings.feet[i] in stance).
using StanceMask = std::uint8_t;

struct LocomotionCommand {
  double vx = 0.0, vy = 0.0, yaw_rate = 0.0;  // heading frame
  // Base height above the ground; negative: the nominal state's (x_nominal's base height above
  // its feet' ground).
  double body_height = -1.0;
  // Swing apex above the lift-off height; negative: 0.2 × the body height.
  double step_height = -1.0;
  // Footholds chosen by the caller for each foot's first touchdown in the horizon (world x, y;
  // the height is the problem's ground). Bit f of next_foothold_given selects foot f; the other
  // feet, and every later touchdown, use the built-in heuristic. The daemon passes its
  // foothold planner's choice here, which adds the capture-point term the built-in one lacks.
  std::array<Eigen::Vector2d, 4> next_foothold{};
  StanceMask next_foothold_given = 0;
};

class LocomotionProblem {
 public:
  // x_nominal: the standing state that defines the nominal joint posture and the feet's
  // positions under the hips. Allocates (set-up).
  LocomotionProblem(std::shared_ptr<const dynamics::Model> model, const Eigen::VectorXd& x_nominal,
                    const LocomotionSettings& settings);

  // Fills every knot for the horizon starting at x0; stance has one mask per running knot.
  // Allocation-free. Throws std::invalid_argument on a wrong schedule length.
  void update(const Eigen::VectorXd& x0, std::span<const StanceMask> stance,
              const LocomotionCommand& command);

  // Sets every running knot's duration (the horizon then spans knots × dt). The MPC stretches
  // its horizon to cover a slow gait's whole cycle. Allocation-free; dt > 0.
  void setKnotDt(double dt);
  double knotDt() const { return settings_.dt; }
  // The ground plane fitted through the feet's last stance positions (foot frames): z = a + b·x +
  // c·y as (a, b, c); the footholds' heights follow it (see update()).
  const Eigen::Vector3d& groundPlane() const { return ground_plane_; }
  // Where foot f last stood (its frame, world; valid after the first update()).
  const Eigen::Vector3d& lastStance(int foot) const { return last_stance_[foot]; }
  // Forgets the feet's last stance positions (the robot was moved or put down elsewhere).
  void resetGround() { have_last_stance_ = false; }

  const std::shared_ptr<ShootingProblem>& problem() const { return problem_; }
  const std::shared_ptr<StateMultibody>& state() const { return state_; }
  // The base height above the ground of x_nominal (the default body height).
  double nominalBodyHeight() const { return nominal_body_height_; }
  const DifferentialActionModelContactFwdDynamics& knot(int k) const { return *knots_[k]; }
  int footFrame(int foot) const { return foot_frames_[foot]; }
  // The swing-foot target at knot k (valid where the foot swings at k).
  const Eigen::Vector3d& swingTarget(int k, int foot) const { return targets_[k][foot]; }
  // Friction coefficient of every knot's cone, in place (allocation-free).
  void setFriction(double mu);
  double friction() const { return settings_.mu; }
  // A guess: x0 at every knot and quasi-static torques for each knot's contacts. Allocates.
  void standingGuess(const Eigen::VectorXd& x0, std::vector<Eigen::VectorXd>& xs,
                     std::vector<Eigen::VectorXd>& us) const;

 private:
  struct KnotTerms {
    int state, control, base_velocity, joint_limits;
    int torque_limits = -1, velocity_limits = -1;  // -1: not added
    std::array<int, 4> swing, force, cone;
    std::array<int, 4> clearance{-1, -1, -1, -1};
  };
  std::shared_ptr<CostSum> makeCosts(KnotTerms& terms, bool terminal);
  void fitGroundPlane();
  // The height of foot `foot`'s next foothold at (x, y): its last stance height, lowered by the
  // plane's fall from there.
  double footholdHeight(int foot, const Eigen::Vector2d& xy) const;

  std::shared_ptr<const dynamics::Model> model_;
  std::shared_ptr<StateMultibody> state_;
  LocomotionSettings settings_;
  Eigen::VectorXd x_nominal_;
  std::array<int, 4> foot_frames_{};
  std::array<Eigen::Vector3d, 4> foot_offsets_;  // nominal foot position in the base frame
  double weight_ = 0.0;                          // m·g
  double nominal_body_height_ = 0.0;             // x_nominal's base above its feet's ground
  std::vector<std::shared_ptr<DifferentialActionModelContactFwdDynamics>> knots_;
  std::vector<std::shared_ptr<IntegratedActionModelEuler>> integrated_;  // the running knots
  std::vector<KnotTerms> terms_;
  std::shared_ptr<DifferentialActionModelContactFwdDynamics> terminal_;
  KnotTerms terminal_terms_{};
  std::shared_ptr<ShootingProblem> problem_;
  std::vector<std::array<Eigen::Vector3d, 4>> targets_;
  // The ground height under each swinging foot per knot (its frame's standing height), the
  // swing-clearance bound: the line from lift-off to touchdown height (−∞ at the lift-off knot).
  std::vector<std::array<double, 4>> swing_ground_;
  std::array<Eigen::VectorXd, 16> holding_;  // control reference per stance mask
  // Blind terrain: where each foot last stood (its frame, world), and the plane fitted through
  // those four points. A swing lands at its own foot's last height, lowered where the plane
  // falls away (never raised: a foot that lands early on rising ground is caught by the
  // contact, one still in the air when its stance starts is not).
  std::array<Eigen::Vector3d, 4> last_stance_{};
  bool have_last_stance_ = false;
  Eigen::Vector3d ground_plane_ = Eigen::Vector3d::Zero();  // z = a + b·x + c·y: (a, b, c)
  dynamics::Data pin_;                                      // for the feet's positions at x0
  Eigen::VectorXd xref_;
};

}  // namespace quadmpc::solver
