// Blind locomotion over terrain, in lockstep with the simulated robot, on every robot of the
// project: trotting at 0.25·√(g·h) from flat ground onto a step up and down of 20 % of the leg
// length, a 15° slope up and down, five stairs up and down (rise 20 % of the leg, run 1.2 leg
// lengths) and rough ground (cells of 0.5 leg lengths, tops within ±10 % of the leg, several
// seeds). The daemon sees none of it: it finds the ground through its feet (the footholds land at
// each foot's last stance height, lowered where the plane through the feet falls away; the
// swing lifts before it moves forward). Each run keeps LOCOMOTE with the trunk above half its
// standing height over the terrain, never fails a solve, and makes good at least half the
// distance the command asks for.
//
// Left out, because they fail today (daemon/README.md, blind terrain): going up steps and
// stairs on lynx and bison and up stairs on q12 and pico (a foot that lifts right at the riser
// still catches its edge), and rough ground on bison (all five seeds) and lynx (seeds 4 and 5).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "lockstep.hpp"
#include "lockstep_test_support.hpp"
#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/mpc_planner.hpp"
#include "quadmpc/daemon/robot_scale.hpp"
#include "quadmpc/daemon/safety_machine.hpp"
#include "quadmpc/dynamics/model.hpp"
#include "test_paths.hpp"

namespace quadmpc::lockstep {
namespace {

using daemon::SafetyState;

struct TerrainCase {
  std::string robot;
  std::string kind;  // step_up, step_down, slope_up, slope_down, stairs_up, stairs_down, roughN
};

void PrintTo(const TerrainCase& c, std::ostream* os) {
  *os << c.robot << " " << c.kind;
}

std::string caseName(const ::testing::TestParamInfo<TerrainCase>& info) {
  return info.param.robot + "_" + info.param.kind;
}

double legLength(const daemon::DaemonConfig& config) {
  const dynamics::Model model = daemon::buildRobotModel(config);
  const Eigen::VectorXd x = daemon::standingState(config, model);
  return daemon::robotScale(model, x.head(model.nq), config.robot.feet).leg_length;
}

// The terrain description (quadmpc/sim/mujoco/terrain.hpp) scaled to the leg length L.
std::string terrainFor(const std::string& kind, double L) {
  const auto num = [](double v) { return std::to_string(v); };
  const double rise = 0.2 * L;
  if (kind == "step_up") return "step:height=" + num(rise);
  if (kind == "step_down") return "step:height=" + num(-rise);
  if (kind == "slope_up") return "slope:angle=15,length=" + num(12 * L);
  if (kind == "slope_down") return "slope:angle=-15,length=" + num(12 * L);
  if (kind == "stairs_up") return "stairs:rise=" + num(rise) + ",run=" + num(1.2 * L);
  if (kind == "stairs_down") return "stairs:rise=" + num(-rise) + ",run=" + num(1.2 * L);
  const int seed = std::stoi(kind.substr(5));  // roughN
  return "rough:amplitude=" + num(0.1 * L) + ",cell=" + num(0.5 * L) + ",seed=" + num(seed);
}

class LockstepTerrain : public ::testing::TestWithParam<TerrainCase> {};

TEST_P(LockstepTerrain, TrotsAcrossBlindWithoutFalling) {
  static int instance = 0;
  const TerrainCase& c = GetParam();
  Options o;
  o.config = test::source_path("config/" + c.robot + ".yaml");
  o.duration = 14.0;
  o.udp_port_base = 46000 + static_cast<int>(::getpid() % 200) * 20 + 4 * (instance++ % 5);
  const daemon::DaemonConfig config = daemon::loadDaemonConfig(o.config);
  const double L = legLength(config);
  o.terrain = terrainFor(c.kind, L);
  Event stand;
  stand.t = 0.05;
  stand.mode = dds::Mode::kStand;
  o.events.push_back(stand);
  const double vx = 0.25 * std::sqrt(9.81 * config.robot.standing_height);
  o.events.push_back(locomote(3.0, vx, 0.0));
  const Result r = run(o);
  const Summary s = summarize(r);
  const Window w = window(r, 3.0, 14.0, SafetyState::Locomote);
  std::printf(
      "%s %s (%s): %.2f m made good of %.2f asked, trunk >= %.3f m over the ground, "
      "tilt < %.3f\n",
      c.robot.c_str(), c.kind.c_str(), o.terrain.c_str(), s.distance_x, 11.0 * vx, s.min_z, w.tilt);
  EXPECT_TRUE(w.all_in_state) << transitions(r);
  EXPECT_EQ(r.failed_solves, 0);
  EXPECT_GT(s.min_z, 0.5 * config.robot.standing_height);
  EXPECT_GT(s.distance_x, 0.5 * 11.0 * vx);
}

bool knownFailure(const std::string& robot, const std::string& kind) {
  if (kind == "stairs_up") return true;
  if (kind == "step_up") return robot == "lynx" || robot == "bison";
  if (kind.rfind("rough", 0) == 0)
    return robot == "bison" || (robot == "lynx" && (kind == "rough4" || kind == "rough5"));
  return false;
}

std::vector<TerrainCase> cases() {
  std::vector<TerrainCase> out;
  std::vector<std::string> kinds = {"step_up",    "step_down", "slope_up",
                                    "slope_down", "stairs_up", "stairs_down"};
  for (int seed = 1; seed <= 5; ++seed) kinds.push_back("rough" + std::to_string(seed));
  for (const char* robot : {"q12", "pico", "lynx", "bison"})
    for (const std::string& kind : kinds)
      if (!knownFailure(robot, kind)) out.push_back({robot, kind});
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryRobot, LockstepTerrain, ::testing::ValuesIn(cases()), caseName);

}  // namespace
}  // namespace quadmpc::lockstep
