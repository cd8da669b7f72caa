#include "quadmpc/daemon/gait_scheduler.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace quadmpc::daemon {

namespace {
std::array<Gait, kNumGaitTypes> defaultTable() {
  std::array<Gait, kNumGaitTypes> table;
  for (int i = 0; i < kNumGaitTypes; ++i) table[i] = defaultGait(static_cast<GaitType>(i));
  return table;
}
}  // namespace

GaitScheduler::GaitScheduler() : GaitScheduler(defaultTable()) {}

GaitScheduler::GaitScheduler(const std::array<Gait, kNumGaitTypes>& table) : table_(table) {
  for (int i = 0; i < kNumGaitTypes; ++i) {
    const Gait& g = table_[i];
    const std::string name = toString(static_cast<GaitType>(i));
    if (g.type != static_cast<GaitType>(i))
      throw std::invalid_argument("gait table: entry " + name + " has another gait's type");
    if (!(g.period_s > 0.0)) throw std::invalid_argument("gait " + name + ": period must be > 0");
    if (!(g.duty > 0.0 && g.duty <= 1.0))
      throw std::invalid_argument("gait " + name + ": duty factor must be in (0, 1]");
    for (double o : g.offset)
      if (!(o >= 0.0 && o < 1.0))
        throw std::invalid_argument("gait " + name + ": phase offsets must be in [0, 1)");
  }
  if (table_[index(GaitType::Stand)].duty != 1.0)
    throw std::invalid_argument("gait stand: duty factor must be 1");
}

void GaitScheduler::request(GaitType type) {
  target_ = type;
  if (type == gait_) {
    latched_ = 0;
    return;
  }
  if (gait_ == GaitType::Stand) {  // from standing every gait can start at once
    gait_ = type;
    phase_ = 0.0;
    return;
  }
  if (type == GaitType::Stand) latched_ = current().contacts(phase_);
}

bool GaitScheduler::retime(GaitType type, double period_s, double duty) {
  if (type == GaitType::Stand || !(period_s > 0.0) || !(duty > 0.0 && duty <= 1.0)) return false;
  Gait& g = table_[index(type)];
  if (type != gait_) {
    g.period_s = period_s;
    g.duty = duty;
    return true;
  }
  pending_.active = g.period_s != period_s || g.duty != duty;
  pending_.period_s = period_s;
  pending_.duty = duty;
  return true;
}

void GaitScheduler::applyPendingTiming() {
  if (!pending_.active) return;
  Gait& g = table_[index(gait_)];
  g.period_s = pending_.period_s;
  g.duty = pending_.duty;
  pending_.active = false;
}

ContactMask GaitScheduler::contacts() const {
  const ContactMask now = current().contacts(phase_);
  return target_ == GaitType::Stand ? static_cast<ContactMask>(now | latched_) : now;
}

double GaitScheduler::swingProgress(int foot) const {
  if (inContact(contacts(), foot)) return -1.0;
  const Gait& g = current();
  return (g.footPhase(phase_, foot) - g.duty) / (1.0 - g.duty);
}

void GaitScheduler::advance(double dt) {
  if (!(dt >= 0.0)) return;
  if (gait_ == GaitType::Stand) return;
  const Gait& g = current();
  double next = phase_ + dt / g.period_s;
  if (target_ == GaitType::Stand) {
    phase_ = next - std::floor(next);
    latched_ |= current().contacts(phase_);
    if (latched_ == kAllFeet) {
      applyPendingTiming();  // the gait stopped: its new timing is for its next start
      gait_ = GaitType::Stand;
      phase_ = 0.0;
      latched_ = 0;
    }
    return;
  }
  if (next >= 1.0 && (target_ != gait_ || pending_.active)) {
    // Cycle boundary: start the new gait or timing, carrying the time past the boundary over.
    const double overshoot_s = (next - 1.0) * g.period_s;
    applyPendingTiming();
    gait_ = target_;
    next = overshoot_s / current().period_s;
  }
  phase_ = next - std::floor(next);
}

void GaitScheduler::contactSchedule(double dt, int n, ContactMask* out) const {
  GaitScheduler preview = *this;
  for (int i = 0; i < n; ++i) {
    out[i] = preview.contacts();
    preview.advance(dt);
  }
}

}  // namespace quadmpc::daemon
