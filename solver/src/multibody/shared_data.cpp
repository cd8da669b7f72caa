#include "quadmpc/solver/multibody/shared_data.hpp"

#include <stdexcept>
#include <string>

namespace quadmpc::solver {

MultibodySharedData::MultibodySharedData(const dynamics::Model& m, int nu_)
    : model(&m), lambda(dynamics::ContactVector::Zero(0)), nu(nu_) {}

void reserveMultibodyWorkspace(Scratch& scratch, const dynamics::Model& model) {
  scratch.reserve<dynamics::Data>(&model, [&] { return std::make_shared<dynamics::Data>(model); });
}

dynamics::Data& multibodyWorkspace(const Scratch& scratch, const dynamics::Model& model) {
  return scratch.get<dynamics::Data>(&model);
}

MultibodySharedData& multibodyShared(DataCollectorAbstract* shared, const char* who) {
  auto* mb = dynamic_cast<MultibodySharedData*>(shared);
  if (!mb) {
    throw std::invalid_argument(std::string(who) +
                                ": needs a multibody knot (its shared data is not multibody)");
  }
  return *mb;
}

int contactIndex(const MultibodySharedData& shared, int frame) {
  if (!shared.contacts) return -1;
  for (int c = 0; c < shared.contacts->count; ++c) {
    if (shared.contacts->contacts[c].frame == frame) return c;
  }
  return -1;
}

}  // namespace quadmpc::solver
