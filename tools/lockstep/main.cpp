// quadmpc-lockstep: runs the daemon's control and MPC path against the simulated robot in
// lockstep on simulated time (see lockstep.hpp) and prints what happened: for tuning the MPC
// and reproducing closed-loop behaviour without the timing of a real run.
//
//   quadmpc-lockstep [--config FILE] [--duration S] [--scenario stand|trot|turn|push]
//                    [--gait trot|walk|pace|bound|pronk] [--vx V | --vx-fraction F]
//                    [--vy V] [--yaw-rate W] [--push N] [--push-at T] [--push-dir lateral|forward]
//                    [--terrain SPEC] [--friction MU] [--solve-every N] [--latency N]
//                    [--set KEY=VALUE]... [--csv FILE] [--summary-json FILE]
//
// --terrain SPEC: the simulator's ground (flat, step:height=H, slope:angle=DEG,
// stairs:rise=R,run=D, rough:amplitude=A; tools/sim/mujoco/include/quadmpc/sim/mujoco/terrain.hpp).
// --friction MU: the simulated ground's friction coefficient instead of simulator.friction.
// --vx-fraction F asks for F times the gait's top speed (gaits.max_speed). --gait stand with the
// push scenario pushes the standing robot.
// Scaled to the config's robot: --vx defaults to 0.25·√(g·h) (h the standing height), the
// push scenario's lateral push to 0.3·m·g for 0.1 s (m the model's total mass).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "lockstep.hpp"
#include "quadmpc/daemon/gait.hpp"

using quadmpc::lockstep::Event;

int main(int argc, char** argv) {
  quadmpc::lockstep::Options o;
  std::string scenario = "stand", csv;
  std::string summary_json;
  std::optional<double> vx, vx_fraction, push_force;
  double yaw_rate = 0.5, vy = 0.0, push_at = 6.0;
  std::string push_dir = "lateral";
  quadmpc::dds::Gait gait = quadmpc::dds::Gait::kTrot;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--config")
      o.config = value();
    else if (a == "--duration")
      o.duration = std::stod(value());
    else if (a == "--scenario")
      scenario = value();
    else if (a == "--vx")
      vx = std::stod(value());
    else if (a == "--vx-fraction")
      vx_fraction = std::stod(value());
    else if (a == "--terrain")
      o.terrain = value();
    else if (a == "--friction")
      o.friction = std::stod(value());
    else if (a == "--push-at")
      push_at = std::stod(value());
    else if (a == "--push-dir")
      push_dir = value();
    else if (a == "--vy")
      vy = std::stod(value());
    else if (a == "--gait") {
      const std::string name = value();
      // The daemon's gait names; its GaitType and the DDS Gait share their numbering.
      const auto found = quadmpc::daemon::gaitFromString(name);
      if (!found) {
        std::fprintf(stderr,
                     "quadmpc-lockstep: unknown gait '%s' (stand, trot, walk, pace, bound, "
                     "pronk)\n",
                     name.c_str());
        return 2;
      }
      gait = static_cast<quadmpc::dds::Gait>(*found);
    } else if (a == "--push")
      push_force = std::stod(value());
    else if (a == "--summary-json")
      summary_json = value();
    else if (a == "--yaw-rate")
      yaw_rate = std::stod(value());
    else if (a == "--solve-every")
      o.solve_every = std::stoi(value());
    else if (a == "--latency")
      o.solve_latency = std::stoi(value());
    else if (a == "--set")
      o.settings.push_back(value());
    else if (a == "--csv")
      csv = value();
    else if (a == "--port")
      o.udp_port_base = std::stoi(value());
    else if (a == "--stall") {
      // EVERY_S:STALL_S[:FROM_S]
      const std::string v = value();
      const auto c1 = v.find(':');
      if (c1 == std::string::npos) throw std::invalid_argument("--stall EVERY_S:STALL_S[:FROM_S]");
      o.stall_every_s = std::stod(v.substr(0, c1));
      const auto c2 = v.find(':', c1 + 1);
      o.stall_s =
          std::stod(v.substr(c1 + 1, c2 == std::string::npos ? std::string::npos : c2 - c1 - 1));
      if (c2 != std::string::npos) o.stall_from_s = std::stod(v.substr(c2 + 1));
    } else if (a == "--print-every")
      o.progress_every = std::stoi(value());
    else {
      std::fprintf(
          stderr,
          "usage: quadmpc-lockstep [--config FILE] [--duration S] [--scenario "
          "stand|trot|turn|push] [--gait G] [--vx V | --vx-fraction F] [--vy V] [--yaw-rate W] "
          "[--push N] [--push-at T] [--push-dir lateral|forward] [--terrain SPEC] [--friction MU] "
          "[--solve-every N] "
          "[--latency N] [--stall EVERY_S:STALL_S[:FROM_S]] [--set KEY=VALUE]... [--csv FILE] "
          "[--summary-json FILE] [--port P]\n"
          "  --vx defaults to 0.25*sqrt(g*h) (h: the config's standing height), --push (the\n"
          "  push scenario's lateral force, N, for 0.1 s) to 0.3*m*g (m: the model's mass)\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (scenario != "stand" && scenario != "trot" && scenario != "turn" && scenario != "push") {
    std::fprintf(stderr, "quadmpc-lockstep: unknown scenario '%s' (stand, trot, turn, push)\n",
                 scenario.c_str());
    return 2;
  }
  quadmpc::lockstep::RobotSize size;
  try {
    size = quadmpc::lockstep::robotSize(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-lockstep: %s\n", e.what());
    return 1;
  }
  if (vx_fraction) vx = *vx_fraction * size.max_speed[static_cast<int>(gait)];
  if (!vx) vx = 0.25 * std::sqrt(size.gravity * size.standing_height);
  if (!push_force) push_force = 0.3 * size.mass * size.gravity;
  std::printf("robot: %.3f kg, standing height %.4f m; vx %.3f m/s (top %.3f)%s\n", size.mass,
              size.standing_height, *vx, size.max_speed[static_cast<int>(gait)],
              scenario == "push" ? (", push " + std::to_string(*push_force) + " N").c_str() : "");
  Event stand;
  stand.t = 0.05;
  stand.mode = quadmpc::dds::Mode::kStand;
  o.events.push_back(stand);
  if (push_dir != "lateral" && push_dir != "forward") {
    std::fprintf(stderr, "quadmpc-lockstep: --push-dir is lateral or forward, not '%s'\n",
                 push_dir.c_str());
    return 2;
  }
  // --gait stand keeps the robot standing (the push scenario's stand-still push).
  if (scenario != "stand" && gait != quadmpc::dds::Gait::kStand) {
    Event go;
    go.t = 3.0;
    go.mode = quadmpc::dds::Mode::kLocomote;
    go.gait = gait;
    if (scenario == "turn")
      go.velocity.yaw_rate = yaw_rate;
    else {
      go.velocity.vx = *vx;
      go.velocity.vy = vy;
    }
    o.events.push_back(go);
  }
  if (scenario == "push") {
    Event push;
    push.t = push_at;
    push.kind = Event::Kind::Push;
    // World frame: the robot starts facing +x, and a push scenario does not turn.
    push.force = push_dir == "lateral" ? Eigen::Vector3d(0.0, *push_force, 0.0)
                                       : Eigen::Vector3d(*push_force, 0.0, 0.0);
    push.duration = 0.1;
    o.events.push_back(push);
  }

  const auto r = quadmpc::lockstep::run(o, [](const quadmpc::lockstep::Sample& s) {
    std::printf(
        "t %5.2f state %d z %.4f (est %.4f) v %+.3f %+.3f wz %+.3f cmd %+.2f %+.2f tilt "
        "%.3f tau %.1f | cost %.3g gap %.2g it %d z_end %.4f K %.3g\n",
        s.t, s.state, s.position.z(), s.estimate.z(), s.velocity.x(), s.velocity.y(), s.yaw_rate,
        s.command.x(), s.command.z(), s.tilt, s.max_torque, s.plan_cost, s.plan_gap,
        s.plan_iterations, s.plan_z_end, s.plan_gain);
    std::printf("      est v %+.3f %+.3f contacts %x feet", s.estimate_velocity.x(),
                s.estimate_velocity.y(), s.contacts);
    for (const auto& p : s.feet) std::printf("  %+.3f %+.3f %+.3f", p.x(), p.y(), p.z());
    std::printf("  base %+.3f %+.3f\n", s.position.x(), s.position.y());
  });
  for (const auto& t : r.transitions) std::printf("%s\n", t.c_str());
  std::vector<double> solve = r.solve_s;
  std::sort(solve.begin(), solve.end());
  if (!solve.empty())
    std::printf("solves %d (failed %d), plan() median %.2f ms p90 %.2f ms max %.2f ms\n", r.solves,
                r.failed_solves, 1e3 * solve[solve.size() / 2], 1e3 * solve[solve.size() * 9 / 10],
                1e3 * solve.back());
  if (r.lost_frames > 0)
    std::printf("CAN frames sent but never taken by the simulator: %llu\n",
                static_cast<unsigned long long>(r.lost_frames));
  if (r.stalled_ticks > 0)
    std::printf("blackouts: %d ticks, %d of them with the trunk below %.3f m\n", r.stalled_ticks,
                r.low_ticks, o.low_height_ratio * r.standing_height);
  {
    // Means over the second half of the run (settled).
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    double zmin = 1e9, zmax = -1e9, tilt = 0.0;
    int n = 0;
    for (const auto& s : r.samples) {
      if (s.t < 0.5 * o.duration) continue;
      sum += Eigen::Vector4d(s.velocity.x(), s.velocity.y(), s.yaw_rate, s.position.z());
      zmin = std::min(zmin, s.position.z());
      zmax = std::max(zmax, s.position.z());
      tilt = std::max(tilt, s.tilt);
      ++n;
    }
    if (n > 0) {
      sum /= n;
      std::printf(
          "second half: mean vx %.3f vy %.3f wz %.3f z %.4f (min %.4f max %.4f) max tilt %.3f\n",
          sum[0], sum[1], sum[2], sum[3], zmin, zmax, tilt);
      std::printf("distance made good: %.3f m forward\n",
                  r.samples.back().position.x() - r.samples.front().position.x());
    }
    const auto summary = quadmpc::lockstep::summarize(r);
    std::printf(
        "foot slip %.2f mm a stance (%d stances); planned constraint violation median %.3g "
        "max %.3g\n",
        summary.foot_slip_mm, summary.stances, summary.plan_violation_median,
        summary.plan_violation_max);
  }
  if (!summary_json.empty()) {
    std::ofstream out(summary_json);
    out << quadmpc::lockstep::toJson(quadmpc::lockstep::summarize(r));
    if (!out) {
      std::fprintf(stderr, "quadmpc-lockstep: cannot write %s\n", summary_json.c_str());
      return 1;
    }
  }
  if (!csv.empty()) {
    std::ofstream out(csv);
    out << "t,state,x,y,z,vx,vy,yaw,yaw_rate,tilt,est_z,cmd_vx,cmd_vy,cmd_wz,max_tau\n";
    for (const auto& s : r.samples)
      out << s.t << ',' << s.state << ',' << s.position.x() << ',' << s.position.y() << ','
          << s.position.z() << ',' << s.velocity.x() << ',' << s.velocity.y() << ',' << s.yaw << ','
          << s.yaw_rate << ',' << s.tilt << ',' << s.estimate.z() << ',' << s.command.x() << ','
          << s.command.y() << ',' << s.command.z() << ',' << s.max_torque << '\n';
  }
  return 0;
}
