// libFuzzer target: URDF text through urdfdom into a Model (buildModelFromUrdfString).
//
// Any input must either be refused with ModelError or give a model the algorithms can use:
// parents before children, unit joint axes, rotations that are rotations, finite numbers,
// ordered limits, physical inertias, positive total mass, and finite gravity torques and mass
// matrix at the neutral configuration. Anything else escaping is a crash of whatever loads it.
#include <console_bridge/console.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/crba.hpp"
#include "quadmpc/dynamics/data.hpp"
#include "quadmpc/dynamics/rnea.hpp"
#include "quadmpc/dynamics/urdf.hpp"

using namespace quadmpc::dynamics;

namespace {

// urdfdom logs every parse error to the console: millions of lines while fuzzing.
const bool quiet = [] {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return true;
}();

void require(bool condition) {
  if (!condition) std::abort();
}

bool isRotation(const Matrix3& R) {
  return R.allFinite() && (R.transpose() * R - Matrix3::Identity()).norm() < 1e-9 &&
         std::abs(R.determinant() - 1.0) < 1e-9;
}

void checkModel(const Model& model) {
  require(model.nbodies() >= 1 && model.bodies[0].parent == -1);
  int nq = 0, nv = 0;
  for (int i = 0; i < model.nbodies(); ++i) {
    const Body& b = model.bodies[i];
    require(i == 0 || (b.parent >= 0 && b.parent < i));
    require(b.idx_q == nq && b.idx_v == nv);
    nq += b.nq;
    nv += b.nv;
    if (i > 0) require(std::abs(b.axis.norm() - 1.0) < 1e-9);
    require(isRotation(b.placement.R) && b.placement.p.allFinite());
    const Inertia& I = b.inertia;
    require(std::isfinite(I.mass) && I.mass >= 0.0 && I.com.allFinite() &&
            I.inertia_com.allFinite());
  }
  require(model.nq == nq && model.nv == nv);
  require(model.nj() == nv - model.jointVelocityOffset());
  for (int j = 0; j < model.nj(); ++j) {
    require(model.lower_position_limit[j] <= model.upper_position_limit[j]);
    require(model.velocity_limit[j] > 0.0 && model.effort_limit[j] > 0.0);
  }
  for (const Frame& f : model.frames) {
    require(f.body >= 0 && f.body < model.nbodies());
    require(isRotation(f.placement.R) && f.placement.p.allFinite());
  }
  require(totalMass(model) > 0.0 && std::isfinite(totalMass(model)));

  Data data(model);
  const VectorX q = neutral(model);
  require(computeGeneralizedGravity(model, data, q).allFinite());
  const MatrixX& M = crba(model, data, q);
  require(M.allFinite());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)quiet;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  for (const RootJoint root : {RootJoint::FreeFlyer, RootJoint::Fixed}) {
    Model model;
    try {
      model = buildModelFromUrdfString(xml, "fuzzed.urdf", root);
    } catch (const ModelError& e) {
      require(std::string(e.what()).starts_with("URDF fuzzed.urdf: "));
      continue;
    }
    checkModel(model);
  }
  return 0;
}
