#pragma once
// The contact schedule: which feet are in stance now and over the MPC horizon, and where each
// swinging foot is in its swing. Transitions are smooth:
//   - gait → gait (neither stand) waits for the current cycle to end, then starts the new gait
//     at its phase 0. Every gait table puts FL's touchdown at phase 0, so FL's contact is
//     continuous and the other feet keep their current contact state until the new table
//     says otherwise;
//   - gait → stand never lifts a foot again: feet in stance are latched in stance, swinging
//     feet finish their swing and latch on touchdown; once all four are down the gait is
//     stand. The number of feet in contact never drops, so no flight phase can appear;
//   - stand → gait starts the gait at once at phase 0;
//   - a new period or duty factor for the running gait (retime) waits for the cycle boundary
//     too, so no foot's phase jumps mid-step; for any other gait it applies at once.
// The scheduler is a small value type: the horizon preview copies it and steps the copy, so the
// preview is exactly what advance() will do (for the same dt). No allocation anywhere.
#include <array>

#include "quadmpc/daemon/gait.hpp"

namespace quadmpc::daemon {

class GaitScheduler {
 public:
  // table[i] is the gait used for GaitType i (defaults: defaultGait). Throws
  // std::invalid_argument on a period ≤ 0, a duty outside (0, 1] or an offset outside [0, 1).
  GaitScheduler();
  explicit GaitScheduler(const std::array<Gait, kNumGaitTypes>& table);

  // Asks for a gait; takes effect as described above. Asking for the current gait cancels a
  // pending switch.
  void request(GaitType type);
  // Sets the period and duty factor of gait `type` (a command's step period and duty factor),
  // effective as described above. Returns false, changing nothing, for stand or for values the
  // table would reject (period ≤ 0, duty outside (0, 1]).
  bool retime(GaitType type, double period_s, double duty);
  // The timing `type` has or will have once a pending retime applies.
  const Gait& gaitTable(GaitType type) const { return table_[index(type)]; }
  bool retimePending() const { return pending_.active; }

  // Moves time forward by dt seconds (dt ≥ 0).
  void advance(double dt);

  GaitType gait() const { return gait_; }      // the gait being executed
  GaitType target() const { return target_; }  // the gait asked for
  bool transitioning() const { return gait_ != target_; }
  double phase() const { return phase_; }  // of the current gait's cycle, [0, 1)
  ContactMask contacts() const;

  // For a swinging foot, the fraction of its swing done in [0, 1); -1 when it is in stance.
  double swingProgress(int foot) const;
  // The current gait's stance duration (for the foothold heuristic).
  double stanceDuration() const { return table_[index(gait_)].stanceDuration(); }
  double swingDuration() const { return table_[index(gait_)].swingDuration(); }

  // contacts at t_now + i·dt for i in [0, n): the schedule over an n-knot horizon.
  void contactSchedule(double dt, int n, ContactMask* out) const;

 private:
  static int index(GaitType t) { return static_cast<int>(t); }
  const Gait& current() const { return table_[index(gait_)]; }
  void applyPendingTiming();

  struct PendingTiming {
    bool active = false;
    double period_s = 0.0, duty = 0.0;
  };

  std::array<Gait, kNumGaitTypes> table_;
  GaitType gait_ = GaitType::Stand;
  GaitType target_ = GaitType::Stand;
  double phase_ = 0.0;
  ContactMask latched_ = 0;  // settling to stand: feet that have landed and stay down
  PendingTiming pending_;    // a retime of the running gait, due at its cycle boundary
};

}  // namespace quadmpc::daemon
