#pragma once
// What a multibody knot shares with its residuals: the rigid-body workspace filled by the knot's
// dynamics (placements, world joint Jacobian, world body velocities, contact forces and, after
// calcDiff, their derivatives) and the knot's active contact set. Residuals read from here
// instead of running the kinematics again.
//
// The workspace (a dynamics::Data, about 90 kB for a 12-joint quadruped) is not the knot's: it is
// the per-thread work space of the knot's Scratch, shared by every knot of the robot evaluated on
// that thread, since nothing in it is needed after the call that filled it. What outlives the
// call is kept here (λ) or in the knot's derivatives (Fx, Fu).
#include "quadmpc/dynamics/contact_dynamics.hpp"
#include "quadmpc/dynamics/data.hpp"
#include "quadmpc/solver/data_collector.hpp"
#include "quadmpc/solver/scratch.hpp"

namespace quadmpc::solver {

struct MultibodySharedData : DataCollectorAbstract {
  MultibodySharedData(const dynamics::Model& model, int nu);

  const dynamics::Model* model;
  // The workspace of the knot's current (or last) call, set by the model at the start of every
  // call (null before the first). It holds this knot's values until another knot is evaluated
  // with the same scratch.
  dynamics::Data* pin = nullptr;
  // The contact forces (or impulses) of the last evaluation, 3 per contact of the set.
  dynamics::ContactVector lambda;
  // The contacts of the last evaluation (owned by the knot's model); null before the first.
  const dynamics::ContactSet* contacts = nullptr;
  // Controls drive the last nu dofs (τ = [0; u]); λ's derivatives with respect to u are the
  // last nu columns of pin->dlambda_dtau.
  int nu;
};

// The robot's workspace in a scratch: reserve (set-up, allocates the first time) and get (no
// allocation). One per robot model, whatever the knot.
void reserveMultibodyWorkspace(Scratch& scratch, const dynamics::Model& model);
dynamics::Data& multibodyWorkspace(const Scratch& scratch, const dynamics::Model& model);

// The shared data of a multibody knot; throws std::invalid_argument when the residual was put in
// a knot whose model is not a multibody model.
MultibodySharedData& multibodyShared(DataCollectorAbstract* shared, const char* who);

// Position of a frame in the active contact set (its rows are 3·index … 3·index + 2 of λ), or -1
// when the frame is not in contact at this knot.
int contactIndex(const MultibodySharedData& shared, int frame);

}  // namespace quadmpc::solver
