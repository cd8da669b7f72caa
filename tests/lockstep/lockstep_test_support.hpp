#pragma once
// What the lockstep closed-loop tests share: a trot command event, the means and extremes of a
// time window of a run, and the run's safety transitions as text for failure messages.
#include <algorithm>
#include <string>

#include "lockstep.hpp"
#include "quadmpc/daemon/safety_machine.hpp"

namespace quadmpc::lockstep {

inline Event locomote(double t, double vx, double yaw_rate) {
  Event e;
  e.t = t;
  e.mode = dds::Mode::kLocomote;
  e.gait = dds::Gait::kTrot;
  e.velocity.vx = vx;
  e.velocity.yaw_rate = yaw_rate;
  return e;
}

// A 0.1 s lateral push on the trunk of `force_y` N at t.
inline Event lateralPush(double t, double force_y) {
  Event e;
  e.t = t;
  e.kind = Event::Kind::Push;
  e.force = {0.0, force_y, 0.0};
  e.duration = 0.1;
  return e;
}

struct Window {
  double vx = 0, vy = 0, wz = 0, z_min = 1e9, z_max = -1e9, tilt = 0;
  bool all_in_state = true;
};

inline Window window(const Result& r, double from, double to, daemon::SafetyState state) {
  Window w;
  int n = 0;
  for (const auto& s : r.samples) {
    if (s.t < from || s.t >= to) continue;
    w.vx += s.velocity.x();
    w.vy += s.velocity.y();
    w.wz += s.yaw_rate;
    w.z_min = std::min(w.z_min, s.position.z());
    w.z_max = std::max(w.z_max, s.position.z());
    w.tilt = std::max(w.tilt, s.tilt);
    w.all_in_state = w.all_in_state && s.state == static_cast<int>(state);
    ++n;
  }
  if (n > 0) {
    w.vx /= n;
    w.vy /= n;
    w.wz /= n;
  }
  return w;
}

inline std::string transitions(const Result& r) {
  std::string s;
  for (const auto& t : r.transitions) s += t + "\n";
  return s;
}

}  // namespace quadmpc::lockstep
