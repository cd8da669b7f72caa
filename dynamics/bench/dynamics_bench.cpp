// Per-call times of the dynamics algorithms on the project's robot, or on any URDF:
//   quadmpc-dynamics-bench [--urdf FILE] [--feet A,B,C,D] [google-benchmark flags]
// Random states are drawn once; each benchmark cycles through them so branch predictors and
// caches see realistic variety.
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <random>
#include <sstream>

#include "quadmpc/dynamics/dynamics.hpp"

namespace qd = quadmpc::dynamics;

namespace {

struct Setup {
  qd::Model model;
  qd::ContactSet contacts;
  std::vector<qd::VectorX> qs, vs, taus;
};

Setup* g_setup = nullptr;

constexpr int kStates = 64;

template <typename Body>
void runOver(benchmark::State& state, Body body) {
  qd::Data data(g_setup->model);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t s = i++ % kStates;
    body(data, g_setup->qs[s], g_setup->vs[s], g_setup->taus[s]);
    benchmark::ClobberMemory();
  }
}

void BM_ForwardKinematicsWithFrames(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto& v, auto&) {
    qd::forwardKinematics(g_setup->model, d, q, v);
    qd::updateFramePlacements(g_setup->model, d);
  });
}
void BM_CrbaWithFactorization(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto&, auto&) {
    qd::crba(g_setup->model, d, q);
    qd::factorizeMassMatrix(g_setup->model, d);
  });
}
void BM_Rnea(benchmark::State& state) {
  runOver(state,
          [](qd::Data& d, auto& q, auto& v, auto& tau) { qd::rnea(g_setup->model, d, q, v, tau); });
}
void BM_Aba(benchmark::State& state) {
  runOver(state,
          [](qd::Data& d, auto& q, auto& v, auto& tau) { qd::aba(g_setup->model, d, q, v, tau); });
}
void BM_RneaDerivatives(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto& v, auto& tau) {
    qd::computeRNEADerivatives(g_setup->model, d, q, v, tau);
  });
}
void BM_AbaDerivatives(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto& v, auto& tau) {
    qd::computeABADerivatives(g_setup->model, d, q, v, tau);
  });
}
void BM_ContactDynamics(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto& v, auto& tau) {
    qd::contactDynamics(g_setup->model, d, q, v, tau, g_setup->contacts);
  });
}
void BM_ContactDynamicsDerivatives(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto& v, auto& tau) {
    qd::computeContactDynamicsDerivatives(g_setup->model, d, q, v, tau, g_setup->contacts);
  });
}
// The solver's call: ∂/∂τ for the actuated (joint) columns only.
void BM_ContactDynamicsDerivativesJointTorques(benchmark::State& state) {
  runOver(state, [](qd::Data& d, auto& q, auto& v, auto& tau) {
    qd::computeContactDynamicsDerivatives(g_setup->model, d, q, v, tau, g_setup->contacts,
                                          g_setup->model.jointVelocityOffset());
  });
}

BENCHMARK(BM_ForwardKinematicsWithFrames);
BENCHMARK(BM_CrbaWithFactorization);
BENCHMARK(BM_Rnea);
BENCHMARK(BM_Aba);
BENCHMARK(BM_RneaDerivatives);
BENCHMARK(BM_AbaDerivatives);
BENCHMARK(BM_ContactDynamics);
BENCHMARK(BM_ContactDynamicsDerivatives);
BENCHMARK(BM_ContactDynamicsDerivativesJointTorques);

std::vector<std::string> splitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string urdf = QUADMPC_DEFAULT_URDF;
  std::string feet = "FL_foot,FR_foot,RL_foot,RR_foot";
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--urdf") == 0 && i + 1 < argc) {
      urdf = argv[++i];
    } else if (std::strcmp(argv[i], "--feet") == 0 && i + 1 < argc) {
      feet = argv[++i];
    } else {
      rest.push_back(argv[i]);
    }
  }
  try {
    static Setup setup{qd::buildModelFromUrdf(urdf), {}, {}, {}, {}};
    for (const auto& name : splitCommas(feet)) setup.contacts.add(setup.model.frameId(name));
    setup.contacts.kd = 50.0;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int s = 0; s < kStates; ++s) {
      setup.qs.push_back(qd::randomConfiguration(setup.model, rng));
      setup.vs.push_back(qd::VectorX::NullaryExpr(setup.model.nv, [&] { return u(rng); }));
      setup.taus.push_back(qd::VectorX::NullaryExpr(setup.model.nv, [&] { return 10 * u(rng); }));
    }
    g_setup = &setup;
    benchmark::AddCustomContext("urdf", urdf);
    benchmark::AddCustomContext("nv", std::to_string(setup.model.nv));
  } catch (const std::exception& e) {
    std::cerr << "quadmpc-dynamics-bench: " << e.what() << "\n";
    return 2;
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
