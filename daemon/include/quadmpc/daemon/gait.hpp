#pragma once
// Periodic gaits as tables: a cycle period, a duty factor (the stance fraction of each foot's
// cycle) and each foot's phase offset. Foot f touches down at gait phase offset_f and stays in
// stance for duty·period; every gait puts FL's touchdown at phase 0, so two gaits agree on FL
// at their cycle boundary (which is where the scheduler switches between them).
#include <array>
#include <optional>
#include <string_view>

#include "quadmpc/daemon/robot_dimensions.hpp"

namespace quadmpc::daemon {

enum class GaitType : std::uint8_t { Stand, Trot, Walk, Pace, Bound, Pronk };
inline constexpr int kNumGaitTypes = 6;

struct Gait {
  GaitType type = GaitType::Stand;
  double period_s = 1.0;
  double duty = 1.0;                      // in (0, 1]; 1 = always in stance
  std::array<double, kNumFeet> offset{};  // touchdown phase of FL, FR, RL, RR in [0, 1)

  // The foot's own phase in [0, 1): 0 at touchdown.
  double footPhase(double gait_phase, int foot) const;
  bool footInStance(double gait_phase, int foot) const;
  ContactMask contacts(double gait_phase) const;
  double stanceDuration() const { return duty * period_s; }
  double swingDuration() const { return (1.0 - duty) * period_s; }
};

// The default table, for a 0.5 s step period (the daemon sets the periods and duty factors from
// the config's gaits: section, MpcPlanner's gait table; its pronk flies shorter):
//   stand  duty 1                                   always four feet
//   trot   0.5 s, duty 0.5, FL RR at 0, FR RL at 0.5  diagonal pairs
//   walk   1.0 s, duty 0.75, FL 0, RR 0.25, FR 0.5, RL 0.75  one foot at a time
//   pace   0.5 s, duty 0.5, FL RL at 0, FR RR at 0.5    lateral pairs
//   bound  0.5 s, duty 0.5, FL FR at 0, RL RR at 0.5    front pair, then rear pair
//   pronk  0.5 s, duty 0.5, all at 0                    all four together, with flight
Gait defaultGait(GaitType type);
const char* toString(GaitType type);
std::optional<GaitType> gaitFromString(std::string_view name);

}  // namespace quadmpc::daemon
