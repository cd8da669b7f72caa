// Parsing and validating quadmpcd's config. Problems are collected, not thrown one at a time,
// so an operator fixing a config sees all of them at once.
#include "quadmpc/daemon/daemon_config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "quadmpc/can/bus_load.hpp"
#include "quadmpc/daemon/policy.hpp"
#include "quadmpc/daemon/robot_scale.hpp"
#include "quadmpc/dynamics/configuration.hpp"
#include "quadmpc/dynamics/urdf.hpp"

namespace quadmpc::daemon {
namespace {

std::string joinLines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// A map key as text. YAML allows any node as a key (`? [a, b]: 1`, `? {a: 1}: 2`), where
// as<std::string>() throws; a config's keys are names, so such a key gets its YAML text, which
// matches no name and is reported as unknown.
std::string keyName(const YAML::Node& key) {
  if (key.IsScalar()) return key.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << key;
  return out.c_str();
}

// Reads one YAML map section, recording "FILE: KEY: REASON" for every bad or unknown key.
class Section {
 public:
  Section(const YAML::Node& node, std::string key, const std::string& file,
          std::vector<std::string>& errors)
      : node_(node), key_(std::move(key)), file_(file), errors_(errors) {
    if (node_ && !node_.IsMap()) error(key_, "must be a map");
  }

  bool present() const { return node_ && node_.IsMap(); }
  std::string key(const std::string& child) const { return key_ + "." + child; }
  void error(const std::string& key, const std::string& reason) const {
    errors_.push_back(fmt::format("{}: {}: {}", file_, key, reason));
  }

  // A finite number in [lo, hi] (hi may be +inf).
  void number(const char* name, double& value, double lo, double hi = INFINITY) {
    seen_.insert(name);
    if (!present() || !node_[name]) return;
    double v = 0.0;
    try {
      v = node_[name].as<double>();
    } catch (const YAML::Exception&) {
      error(key(name), "'" + node_[name].as<std::string>("?") + "' is not a number");
      return;
    }
    if (!std::isfinite(v)) {
      error(key(name), fmt::format("{} is not a finite number", v));
    } else if (v < lo || v > hi) {
      error(key(name), std::isinf(hi) ? fmt::format("{} is below the minimum {}", v, lo)
                                      : fmt::format("{} is outside [{}, {}]", v, lo, hi));
    } else {
      value = v;
    }
  }
  void integer(const char* name, int& value, int lo, int hi) {
    double v = value;
    number(name, v, lo, hi);
    if (v != std::floor(v)) {
      error(key(name), fmt::format("{} is not an integer", v));
      return;
    }
    value = static_cast<int>(v);
  }
  void text(const char* name, std::string& value) {
    seen_.insert(name);
    if (!present() || !node_[name]) return;
    if (!node_[name].IsScalar()) {
      error(key(name), "must be a string");
      return;
    }
    value = node_[name].as<std::string>();
  }
  void boolean(const char* name, bool& value) {
    seen_.insert(name);
    if (!present() || !node_[name]) return;
    try {
      value = node_[name].as<bool>();
    } catch (const YAML::Exception&) {
      error(key(name), "must be true or false");
    }
  }
  YAML::Node child(const char* name) {
    seen_.insert(name);
    return present() ? node_[name] : YAML::Node();
  }
  // Call last: every key not read is a typo or a misplaced key.
  void rejectUnknown() const {
    if (!present()) return;
    for (const auto& kv : node_) {
      const auto name = keyName(kv.first);
      if (!seen_.count(name)) error(key(name), "unknown key");
    }
  }

 private:
  YAML::Node node_;
  std::string key_;
  const std::string& file_;
  std::vector<std::string>& errors_;
  std::set<std::string> seen_;
};

// A map of joint name -> number.
void jointNumbers(const YAML::Node& node, const std::string& key, const std::string& file,
                  std::vector<std::string>& errors, std::map<std::string, double>& out) {
  if (!node) return;
  if (!node.IsMap()) {
    errors.push_back(fmt::format("{}: {}: must be a map of joint name to value", file, key));
    return;
  }
  for (const auto& kv : node) {
    const auto name = keyName(kv.first);
    try {
      const double v = kv.second.as<double>();
      if (!std::isfinite(v)) {
        errors.push_back(fmt::format("{}: {}.{}: {} is not a finite number", file, key, name, v));
      } else {
        out[name] = v;
      }
    } catch (const YAML::Exception&) {
      errors.push_back(fmt::format("{}: {}.{}: not a number", file, key, name));
    }
  }
}

void parseRobot(const YAML::Node& root, const std::string& file, const std::string& dir,
                DaemonConfig& c, std::vector<std::string>& errors) {
  Section s(root["robot"], "robot", file, errors);
  if (!s.present()) {
    errors.push_back(fmt::format("{}: robot: missing section", file));
    return;
  }
  std::string urdf;
  s.text("urdf", urdf);
  if (urdf.empty()) {
    s.error("robot.urdf", "missing");
  } else {
    const std::filesystem::path p(urdf);
    c.robot.urdf_path = p.is_absolute() ? p.string() : (std::filesystem::path(dir) / p).string();
  }
  s.text("imu_link", c.robot.imu_link);
  if (const auto feet = s.child("feet")) {
    if (!feet.IsSequence() || feet.size() != kNumFeet) {
      s.error("robot.feet", "must list 4 foot links (FL, FR, RL, RR)");
    } else {
      for (int f = 0; f < kNumFeet; ++f) {
        if (feet[f].IsScalar()) {
          c.robot.feet[f] = feet[f].Scalar();
        } else {
          s.error("robot.feet", fmt::format("entry {} must be a link name", f + 1));
        }
      }
    }
  }
  s.number("armature", c.robot.armature, 0.0, 10.0);
  s.number("foot_radius", c.robot.foot_radius, 0.0, 0.2);
  (void)s.child("mesh_search_path");  // the simulator's (tools/sim/README.md): meshes only
  if (const auto pose = s.child("standing_pose")) {
    Section p(pose, "robot.standing_pose", file, errors);
    if (const auto pos = p.child("base_position")) {
      if (!pos.IsSequence() || pos.size() != 3) {
        p.error("robot.standing_pose.base_position", "must be [x, y, z]");
      } else {
        c.robot.standing_height = pos[2].as<double>(0.0);
        if (!(c.robot.standing_height > 0.0 && c.robot.standing_height < 10.0))
          p.error("robot.standing_pose.base_position",
                  fmt::format("z = {} is not a standing height above the ground (m)",
                              c.robot.standing_height));
      }
    } else {
      p.error("robot.standing_pose.base_position",
              "missing (the standing base height, which sizes the gait and command defaults)");
    }
    p.child("base_orientation_xyzw");
    jointNumbers(p.child("joints"), "robot.standing_pose.joints", file, errors,
                 c.robot.standing_joints);
    p.rejectUnknown();
  } else {
    s.error("robot.standing_pose", "missing (the daemon stands the robot up to it)");
  }
  s.rejectUnknown();
}

// security: {keystore, enclave, enforce}. The section asks for DDS Security (enforced unless
// it says otherwise); without it, ROS 2's variables decide, as they would for a ROS 2 node.
void parseSecurity(const YAML::Node& root, const std::string& file, DaemonConfig& c,
                   std::vector<std::string>& errors) {
  c.security = dds::securityFromEnvironment("/robot");
  Section s(root["security"], "security", file, errors);
  if (!s.present()) return;
  c.security.source = file + ": security";
  c.security.enable = true;
  c.security.enforce = true;
  c.security.keystore.clear();
  s.boolean("enable", c.security.enable);
  s.boolean("enforce", c.security.enforce);
  s.text("keystore", c.security.keystore);
  s.text("enclave", c.security.enclave);
  s.rejectUnknown();
  if (c.security.enable && c.security.keystore.empty())
    s.error(s.key("keystore"), "missing (the keystore made by quadmpc-keys create)");
  // A relative keystore is relative to the config file, like robot.urdf.
  const auto dir = std::filesystem::path(file).parent_path();
  if (!c.security.keystore.empty() && std::filesystem::path(c.security.keystore).is_relative())
    c.security.keystore = (dir / c.security.keystore).lexically_normal().string();
}

void parseDaemonSections(const YAML::Node& root, const std::string& file, DaemonConfig& c,
                         std::vector<std::string>& errors) {
  {
    Section s(root["control"], "control", file, errors);
    std::string mode = "torque";
    s.text("mode", mode);
    if (mode == "torque") {
      c.control.mode = ControlMode::Torque;
    } else if (mode == "joint_impedance") {
      c.control.mode = ControlMode::JointImpedance;
    } else {
      s.error("control.mode", "'" + mode + "' is neither 'torque' nor 'joint_impedance'");
    }
    s.number("rate_hz", c.control.rate_hz, 100.0, 10'000.0);
    s.number("impedance_kp", c.control.impedance_kp, 0.0);
    s.number("impedance_kd", c.control.impedance_kd, 0.0);
    s.number("hold_kp", c.control.hold_kp, 0.0);
    s.number("hold_kd", c.control.hold_kd, 0.0);
    s.number("torque_limit", c.control.torque_limit, 0.0);
    if (c.control.mode == ControlMode::JointImpedance) {
      for (const auto& [key, value] : {std::pair{"impedance_kp", c.control.impedance_kp},
                                       std::pair{"impedance_kd", c.control.impedance_kd}}) {
        if (std::isnan(value))
          s.error(s.key(key), "missing (control.mode joint_impedance needs the drivers' gains)");
      }
    }
    s.rejectUnknown();
  }
  {
    Section s(root["imu"], "imu", file, errors);
    s.text("source", c.imu.source);
    if (c.imu.source != "dds") s.error("imu.source", "'" + c.imu.source + "' is not 'dds'");
    s.text("topic", c.imu.topic);
    s.number("timeout_s", c.imu.timeout_s, 1e-3, 10.0);
    s.rejectUnknown();
  }
  {
    Section s(root["safety"], "safety", file, errors);
    auto& l = c.safety;
    s.number("motor_timeout_s", l.motor_timeout_s, 1e-3, 1.0);
    s.number("max_temperature_c", l.max_temperature_c, 0.0, 150.0);
    s.number("joint_limit_margin", l.joint_limit_margin, 0.0, 0.5);
    s.number("max_tilt_rad", l.max_tilt_rad, 0.0, M_PI);
    s.number("max_policy_age_s", l.max_policy_age_s, 1e-3, 1.0);
    s.number("stand_up_duration_s", l.stand_up_duration_s, 0.1, 30.0);
    s.number("sit_down_duration_s", l.sit_down_duration_s, 0.1, 30.0);
    s.number("pd_kp", l.pd_kp, 0.0);
    s.number("pd_kd", l.pd_kd, 0.0);
    s.number("damping_kd", l.damping_kd, 0.0);
    s.number("shutdown_damping_s", l.shutdown_damping_s, 0.0, 10.0);
    for (const auto& [key, value] : {std::pair{"pd_kp", l.pd_kp}, std::pair{"pd_kd", l.pd_kd},
                                     std::pair{"damping_kd", l.damping_kd}}) {
      if (std::isnan(value))
        s.error(s.key(key), "missing (it depends on the robot's size and motors: no default)");
    }
    if (l.pd_kp <= 0.0) s.error("safety.pd_kp", "must be positive");
    if (l.damping_kd <= 0.0)
      s.error("safety.damping_kd", "must be positive (DAMPING needs kd > 0)");
    if (const auto limits = s.child("joint_limits")) {
      if (!limits.IsMap()) {
        s.error("safety.joint_limits", "must map joint names to [lower, upper]");
      } else {
        for (const auto& kv : limits) {
          const auto name = keyName(kv.first);
          const auto key = "safety.joint_limits." + name;
          if (!kv.second.IsSequence() || kv.second.size() != 2) {
            s.error(key, "must be [lower, upper]");
            continue;
          }
          const double lo = kv.second[0].as<double>(NAN), hi = kv.second[1].as<double>(NAN);
          if (!std::isfinite(lo) || !std::isfinite(hi)) {
            s.error(key, "bounds must be finite numbers");
          } else if (lo >= hi) {
            s.error(key, fmt::format("lower {} is not below upper {}", lo, hi));
          } else {
            l.joint_limits[name] = {lo, hi};
          }
        }
      }
    }
    jointNumbers(s.child("sitting_pose"), "safety.sitting_pose", file, errors, l.sitting_joints);
    s.rejectUnknown();
  }
  {
    Section s(root["commands"], "commands", file, errors);
    auto& k = c.commands;
    if (c.robot.standing_height > 0.0) k = commandLimitsFor(c.robot.standing_height);
    s.number("max_forward_speed", k.max_forward_speed, 0.0, 10.0);
    s.number("max_lateral_speed", k.max_lateral_speed, 0.0, 10.0);
    s.number("max_yaw_rate", k.max_yaw_rate, 0.0, 20.0);
    s.number("min_step_period", k.min_step_period, 0.05, 5.0);
    s.number("max_step_period", k.max_step_period, 0.05, 5.0);
    s.number("min_duty_factor", k.min_duty_factor, 0.0, 1.0);
    s.number("max_duty_factor", k.max_duty_factor, 0.0, 1.0);
    s.number("min_step_height", k.min_step_height, 0.0, 1.0);
    s.number("max_step_height", k.max_step_height, 0.0, 1.0);
    s.number("min_body_height", k.min_body_height, 0.0, 2.0);
    s.number("max_body_height", k.max_body_height, 0.0, 2.0);
    s.number("velocity_timeout_s", k.velocity_timeout_s, 0.01, 60.0);
    s.number("velocity_decay_s", k.velocity_decay_s, 0.0, 60.0);
    s.number("command_lease_s", k.command_lease_s, 0.0, 60.0);
    const auto order = [&](const char* lo, double a, const char* hi, double b) {
      if (a > b) s.error(s.key(lo), fmt::format("{} is above {} = {}", a, hi, b));
    };
    order("min_step_period", k.min_step_period, "max_step_period", k.max_step_period);
    order("min_duty_factor", k.min_duty_factor, "max_duty_factor", k.max_duty_factor);
    order("min_step_height", k.min_step_height, "max_step_height", k.max_step_height);
    order("min_body_height", k.min_body_height, "max_body_height", k.max_body_height);
    s.rejectUnknown();
  }
  {
    Section s(root["gaits"], "gaits", file, errors);
    auto& g = c.gaits;
    if (c.robot.standing_height > 0.0) g = gaitDefaultsFor(c.robot.standing_height);
    s.text("default", g.gait);
    static const std::set<std::string> known = {"stand", "trot", "walk", "pace", "bound", "pronk"};
    if (!known.count(g.gait))
      s.error("gaits.default",
              "'" + g.gait + "' is not one of stand, trot, walk, pace, bound, pronk");
    s.number("step_period", g.step_period, c.commands.min_step_period, c.commands.max_step_period);
    s.number("duty_factor", g.duty_factor, c.commands.min_duty_factor, c.commands.max_duty_factor);
    s.number("step_height", g.step_height, c.commands.min_step_height, c.commands.max_step_height);
    s.number("body_height", g.body_height, c.commands.min_body_height, c.commands.max_body_height);
    s.number("capture_gain", g.capture_gain, -1.0, 1.0);
    s.number("max_step", g.max_step, 0.01, 0.5);
    s.number("velocity_trim_gain", g.velocity_trim_gain, 0.0, 10.0);
    s.number("velocity_trim_limit", g.velocity_trim_limit, 0.0, 1.0);
    {
      // Per gait: gaits.<name>: { max_speed, step_height_scale, period, duty_factor } (the
      // last two for the walk and the pronk; the two-beat gaits follow step_period and
      // duty_factor).
      static const char* names[] = {"stand", "trot", "walk", "pace", "bound", "pronk"};
      const double top = c.commands.max_forward_speed;
      for (int i = 1; i < 6; ++i) {
        if (g.max_speed[i] < 0.0) g.max_speed[i] = (i == 2 ? 0.45 : 1.0) * top;
        const bool own_timing = i == 2 || i == 5;
        if (own_timing && g.period[i] < 0.0) g.period[i] = (i == 2 ? 2.0 : 0.8) * g.step_period;
        if (own_timing && g.duty[i] < 0.0) g.duty[i] = i == 2 ? 0.75 : 0.6;
        Section gs(s.child(names[i]), std::string("gaits.") + names[i], file, errors);
        gs.number("max_speed", g.max_speed[i], 0.0, top);
        gs.number("step_height_scale", g.step_height_scale[i], 0.0, 3.0);
        if (own_timing) {
          gs.number("period", g.period[i], c.commands.min_step_period,
                    2.0 * c.commands.max_step_period);
          gs.number("duty_factor", g.duty[i], 0.05, 1.0);
        } else if (gs.present() && (gs.child("period") || gs.child("duty_factor"))) {
          gs.error(gs.key("period"),
                   std::string(names[i]) +
                       " follows gaits.step_period and gaits.duty_factor (and the commands)");
        }
        gs.rejectUnknown();
      }
    }
    s.rejectUnknown();
  }
  {
    Section s(root["estimator"], "estimator", file, errors);
    auto& e = c.estimator;
    s.number("contact_force_ratio", e.contact_force_ratio, 0.0, 4.0);
    s.number("accel_noise", e.accel_noise, 1e-6, 100.0);
    s.number("foot_stance_noise", e.foot_stance_noise, 1e-9, 10.0);
    s.number("foot_swing_noise", e.foot_swing_noise, 1e-6, 1000.0);
    s.number("foot_position_noise", e.foot_position_noise, 1e-9, 10.0);
    s.number("foot_velocity_noise", e.foot_velocity_noise, 1e-9, 100.0);
    s.number("foot_height_noise", e.foot_height_noise, 1e-9, 10.0);
    s.rejectUnknown();
  }
  {
    Section s(root["threads"], "threads", file, errors);
    const auto thread = [&](const char* name, ThreadConfig& t) {
      Section ts(s.child(name), std::string("threads.") + name, file, errors);
      ts.integer("priority", t.priority, 0, 99);
      ts.integer("cpu", t.cpu, -1, 1023);
      ts.integer("stack_kb", t.stack_kb, 64, 65536);
      ts.rejectUnknown();
    };
    thread("control", c.threads.control);
    thread("io", c.threads.io);
    thread("solver", c.threads.solver);
    s.integer("library_stack_kb", c.threads.library_stack_kb, 64, 65536);
    s.boolean("lock_memory", c.threads.lock_memory);
    s.rejectUnknown();
  }
  parseSecurity(root, file, c, errors);
  {
    Section s(root["telemetry"], "telemetry", file, errors);
    s.number("joint_states_rate_hz", c.telemetry.joint_states_rate_hz, 100.0, 1000.0);
    s.number("status_rate_hz", c.telemetry.status_rate_hz, 1.0, 1000.0);
    s.number("odometry_rate_hz", c.telemetry.odometry_rate_hz, 1.0, 1000.0);
    s.number("tf_rate_hz", c.telemetry.tf_rate_hz, 1.0, 1000.0);
    s.number("plan_rate_hz", c.telemetry.plan_rate_hz, 0.0, 100.0);
    s.integer("dds_domain", c.telemetry.dds_domain, -1, 232);
    s.rejectUnknown();
  }
  {
    Section s(root["solver"], "solver", file, errors);
    auto& v = c.solver;
    s.integer("knots", v.knots, 2, kMaxKnots);
    s.number("dt", v.dt, 1e-3, 0.1);
    s.integer("iterations", v.iterations, 1, 100);
    s.integer("threads", v.threads, 1, 64);
    // The solver's OpenMP team inherits its thread's CPU pin (and SCHED_FIFO priority): pinned
    // to one CPU, a team of two shares one core, and the q12 demo's solves took 41 ms instead of
    // 4 and the robot fell.
    if (v.threads > 1 && c.threads.solver.cpu >= 0) {
      errors.push_back(fmt::format(
          "{}: solver.threads is {} but threads.solver.cpu pins the solver, and with it its "
          "whole OpenMP team, to CPU {}: set threads.solver.cpu: -1 (or solver.threads: 1)",
          file, v.threads, c.threads.solver.cpu));
    }
    std::string parallel_riccati = toString(v.parallel_riccati);
    s.text("parallel_riccati", parallel_riccati);
    if (const auto p = parallelRiccatiFromString(parallel_riccati)) {
      v.parallel_riccati = *p;
    } else {
      errors.push_back(fmt::format("{}: solver.parallel_riccati: '{}' is not auto, on or off", file,
                                   parallel_riccati));
    }
    s.number("rate_hz", v.rate_hz, 1.0, 1000.0);
    s.number("max_duty_cycle", v.max_duty_cycle, 0.1, 1.0);
    s.number("friction_coefficient", v.friction_coefficient, 0.01, 5.0);
    std::string method = toString(v.method);
    s.text("method", method);
    if (const auto m = solverMethodFromString(method)) {
      v.method = *m;
    } else {
      errors.push_back(
          fmt::format("{}: solver.method: '{}' is not fddp, box-fddp or proxddp", file, method));
    }
    {
      Section k(s.child("constraints"), "solver.constraints", file, errors);
      auto& kc = v.constraints;
      k.integer("cone_facets", kc.cone_facets, 3, 64);
      k.number("min_normal_force", kc.min_normal_force, 0.0, 1e4);
      k.boolean("torque_limits", kc.torque_limits);
      k.boolean("velocity_limits", kc.velocity_limits);
      k.boolean("swing_clearance", kc.swing_clearance);
      k.rejectUnknown();
    }
    {
      Section p(s.child("proxddp"), "solver.proxddp", file, errors);
      auto& pc = v.proxddp;
      p.number("mu_init", pc.mu_init, 1e-12, 1e3);
      p.number("mu_min", pc.mu_min, 1e-12, 1e3);
      p.number("mu_update_factor", pc.mu_update_factor, 1e-6, 0.99);
      p.number("primal_tolerance", pc.primal_tolerance, 1e-12, 1e3);
      p.number("dual_tolerance", pc.dual_tolerance, 1e-12, 1e6);
      p.boolean("update_multipliers_at_exit", pc.update_multipliers_at_exit);
      p.number("multiplier_limit", pc.multiplier_limit, 0.0, 1e12);
      p.number("multiplier_step", pc.multiplier_step, 0.0, 1.0);
      p.rejectUnknown();
      if (pc.mu_min > pc.mu_init) {
        errors.push_back(fmt::format("{}: solver.proxddp.mu_min ({}) exceeds mu_init ({})", file,
                                     pc.mu_min, pc.mu_init));
      }
    }
    Section w(s.child("weights"), "solver.weights", file, errors);
    auto& ww = v.weights;
    w.number("base_position", ww.base_position, 0.0);
    w.number("base_orientation", ww.base_orientation, 0.0);
    w.number("base_linear_velocity", ww.base_linear_velocity, 0.0);
    w.number("base_angular_velocity", ww.base_angular_velocity, 0.0);
    w.number("joint_position", ww.joint_position, 0.0);
    w.number("joint_velocity", ww.joint_velocity, 0.0);
    w.number("torque", ww.torque, 0.0);
    w.number("contact_force", ww.contact_force, 0.0);
    w.number("swing_foot", ww.swing_foot, 0.0);
    w.number("friction_cone", ww.friction_cone, 0.0);
    w.number("terminal_scale", ww.terminal_scale, 0.0);
    w.rejectUnknown();
    s.rejectUnknown();
  }
}

void applyBusOverrides(DaemonConfig& c, const std::vector<std::string>& overrides,
                       std::vector<std::string>& errors) {
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == o.size()) {
      errors.push_back(fmt::format("--bus {}: expected NAME=SPEC", o));
      continue;
    }
    const auto name = o.substr(0, eq);
    const int bus = c.motors.find_bus(name);
    if (bus < 0) {
      errors.push_back(fmt::format("--bus {}: no bus named '{}' in {}", o, name, c.path));
      continue;
    }
    c.motors.buses[bus].spec = o.substr(eq + 1);
  }
}

// "a.b.c=VALUE": walks the maps a, b and sets scalar c. The top-level section a must exist; a
// missing map below it is made (gaits.pronk.period on a config without a gaits.pronk map): a
// misspelt one is still an error, the section's unknown key. The root is rebuilt from text
// afterwards, so the node is edited in place.
void applySetting(YAML::Node& root, const std::string& setting, std::vector<std::string>& errors) {
  const auto eq = setting.find('=');
  if (eq == std::string::npos || eq == 0) {
    errors.push_back(fmt::format("--set {}: expected KEY=VALUE", setting));
    return;
  }
  const std::string key = setting.substr(0, eq), value = setting.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = node[parts[i]];
    if (!next && i > 0) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = node[parts[i]];
    }
    if (!next || !next.IsMap()) {
      errors.push_back(fmt::format("--set {}: no map '{}' in the config", setting, parts[i]));
      return;
    }
    node.reset(next);
  }
  if (node[parts.back()] && !node[parts.back()].IsScalar()) {
    errors.push_back(fmt::format("--set {}: '{}' is not a single value", setting, key));
    return;
  }
  node[parts.back()] = value;
}

}  // namespace

DaemonConfigError::DaemonConfigError(std::vector<std::string> errors)
    : std::runtime_error(joinLines(errors)), errors_(std::move(errors)) {}

RobotBinding bindToModel(const DaemonConfig& c, const dynamics::Model& model,
                         std::vector<std::string>& errors) {
  RobotBinding b;
  b.joint_to_motor.fill(-1);
  const auto& file = c.path;
  if (model.nj() != kNumJoints) {
    errors.push_back(fmt::format("{}: robot.urdf: {} has {} actuated joints, quadmpcd drives {}",
                                 file, c.robot.urdf_path, model.nj(), kNumJoints));
    return b;
  }
  const auto isJoint = [&](const std::string& name) {
    for (const auto& j : model.joint_names)
      if (j == name) return true;
    return false;
  };
  for (const auto& m : c.motors.motors) {
    if (!isJoint(m.joint))
      errors.push_back(
          fmt::format("{}: motors ({}): joint '{}' is not an actuated joint of the URDF {}", file,
                      m.joint, m.joint, c.robot.urdf_path));
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& name = model.joint_names[j];
    const int m = c.motors.find_joint(name);
    if (m < 0) {
      errors.push_back(fmt::format("{}: motors: joint '{}' has no motor", file, name));
      continue;
    }
    b.joint_to_motor[j] = m;
    const auto& motor = c.motors.motors[m];
    // Joint-space quantities the daemon sends, turned into the motor's units and compared with
    // what its MIT frame can carry: beyond the range the codec would clamp silently.
    double lo = model.lower_position_limit[j], hi = model.upper_position_limit[j];
    if (const auto it = c.safety.joint_limits.find(name); it != c.safety.joint_limits.end()) {
      lo = it->second[0];
      hi = it->second[1];
    }
    const std::string key = c.safety.joint_limits.count(name) ? "safety.joint_limits." + name
                                                              : "robot.urdf (" + name + ")";
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      errors.push_back(
          fmt::format("{}: {}: joint has no finite limits; set safety.joint_limits", file, key));
    } else {
      const double margin = c.safety.joint_limit_margin;
      for (const double q : {lo - margin, hi + margin}) {
        const double q_motor = (q - motor.zero_offset) * motor.gear_ratio * motor.sign;
        if (std::abs(q_motor) > motor.ranges.position)
          errors.push_back(fmt::format(
              "{}: {}: limit {:.3f} rad (with margin) is {:.3f} rad at motor {}, beyond its "
              "position range +-{}",
              file, key, q, q_motor, motor.joint, motor.ranges.position));
      }
    }
    const double g2 = motor.gear_ratio * motor.gear_ratio;
    const auto gain = [&](const char* k, double value, double max) {
      if (value / g2 > max)
        errors.push_back(
            fmt::format("{}: {}: {} at joint {} is {} at the motor, beyond its range {}", file, k,
                        value, name, value / g2, max));
    };
    gain("safety.pd_kp", c.safety.pd_kp, motor.ranges.kp_max);
    gain("safety.pd_kd", c.safety.pd_kd, motor.ranges.kd_max);
    gain("safety.damping_kd", c.safety.damping_kd, motor.ranges.kd_max);
    if (c.control.mode == ControlMode::JointImpedance) {
      gain("control.impedance_kp", c.control.impedance_kp, motor.ranges.kp_max);
      gain("control.impedance_kd", c.control.impedance_kd, motor.ranges.kd_max);
    } else {
      gain("control.hold_kp", c.control.hold_kp, motor.ranges.kp_max);
      gain("control.hold_kd", c.control.hold_kd, motor.ranges.kd_max);
    }
    const double tau_max = motor.ranges.torque * motor.gear_ratio;
    if (c.control.torque_limit > 0.0) {
      if (c.control.torque_limit > tau_max)
        errors.push_back(
            fmt::format("{}: control.torque_limit: {} N m is beyond joint {}'s motor range {} N m",
                        file, c.control.torque_limit, name, tau_max));
    } else if (const double effort = model.effort_limit[j];
               !(std::isfinite(effort) && effort > 0.0)) {
      errors.push_back(fmt::format(
          "{}: control.torque_limit: missing, and the URDF gives joint {} no effort limit", file,
          name));
    } else if (effort > tau_max) {
      errors.push_back(fmt::format(
          "{}: control.torque_limit: missing, and joint {}'s URDF effort limit {} N m is beyond "
          "its motor range {} N m; set control.torque_limit",
          file, name, effort, tau_max));
    }
    if (const auto it = c.robot.standing_joints.find(name); it == c.robot.standing_joints.end()) {
      errors.push_back(fmt::format(
          "{}: robot.standing_pose.joints: joint '{}' has no standing angle", file, name));
    } else if (std::isfinite(lo) && std::isfinite(hi) && (it->second < lo || it->second > hi)) {
      errors.push_back(fmt::format(
          "{}: robot.standing_pose.joints.{}: {} is outside the joint's limits [{}, {}]", file,
          name, it->second, lo, hi));
    }
    if (const auto it = c.safety.sitting_joints.find(name);
        it != c.safety.sitting_joints.end() && std::isfinite(lo) && std::isfinite(hi) &&
        (it->second < lo || it->second > hi)) {
      errors.push_back(
          fmt::format("{}: safety.sitting_pose.{}: {} is outside the joint's limits [{}, {}]", file,
                      name, it->second, lo, hi));
    }
  }
  for (const auto& [name, v] : c.robot.standing_joints) {
    (void)v;
    if (!isJoint(name))
      errors.push_back(
          fmt::format("{}: robot.standing_pose.joints.{}: unknown joint of the URDF", file, name));
  }
  for (const auto& [name, v] : c.safety.joint_limits) {
    (void)v;
    if (!isJoint(name))
      errors.push_back(
          fmt::format("{}: safety.joint_limits.{}: unknown joint of the URDF", file, name));
  }
  for (const auto& [name, v] : c.safety.sitting_joints) {
    (void)v;
    if (!isJoint(name))
      errors.push_back(
          fmt::format("{}: safety.sitting_pose.{}: unknown joint of the URDF", file, name));
  }
  for (const auto* frame : {&c.robot.imu_link}) {
    if (!model.hasFrame(*frame))
      errors.push_back(
          fmt::format("{}: robot.imu_link: '{}' is not a frame of the URDF", file, *frame));
  }
  for (const auto& foot : c.robot.feet) {
    if (!model.hasFrame(foot))
      errors.push_back(fmt::format("{}: robot.feet: '{}' is not a frame of the URDF", file, foot));
  }
  return b;
}

std::optional<SolverMethod> solverMethodFromString(const std::string& name) {
  if (name == "fddp") return SolverMethod::kFddp;
  if (name == "box-fddp") return SolverMethod::kBoxFddp;
  if (name == "proxddp") return SolverMethod::kProxDdp;
  return std::nullopt;
}

std::optional<ParallelRiccatiSetting> parallelRiccatiFromString(const std::string& name) {
  if (name == "auto") return ParallelRiccatiSetting::kAuto;
  if (name == "on") return ParallelRiccatiSetting::kOn;
  if (name == "off") return ParallelRiccatiSetting::kOff;
  return std::nullopt;
}

const char* toString(ParallelRiccatiSetting setting) {
  switch (setting) {
    case ParallelRiccatiSetting::kAuto:
      return "auto";
    case ParallelRiccatiSetting::kOn:
      return "on";
    case ParallelRiccatiSetting::kOff:
      return "off";
  }
  return "?";
}

const char* toString(SolverMethod method) {
  switch (method) {
    case SolverMethod::kFddp:
      return "fddp";
    case SolverMethod::kBoxFddp:
      return "box-fddp";
    case SolverMethod::kProxDdp:
      return "proxddp";
  }
  return "?";
}

DaemonConfig loadDaemonConfig(const std::string& path,
                              const std::vector<std::string>& bus_overrides,
                              const std::vector<std::string>& settings) {
  std::ifstream in(path);
  if (!in) throw DaemonConfigError({fmt::format("{}: cannot read the file", path)});
  std::stringstream text;
  text << in.rdbuf();
  return parseDaemonConfig(text.str(), path, bus_overrides, settings);
}

DaemonConfig parseDaemonConfig(std::string text, const std::string& path,
                               const std::vector<std::string>& bus_overrides,
                               const std::vector<std::string>& settings) {
  std::vector<std::string> errors;
  DaemonConfig c;
  c.path = path;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw DaemonConfigError({fmt::format("{}: not valid YAML: {}", path, e.what())});
  }
  if (!root.IsMap()) throw DaemonConfigError({fmt::format("{}: top level must be a map", path)});
  if (!settings.empty()) {
    for (const auto& s : settings) applySetting(root, s, errors);
    if (!errors.empty()) throw DaemonConfigError(std::move(errors));
    YAML::Emitter out;
    out << root;
    text = out.c_str();
  }

  static const std::set<std::string> sections = {
      "buses",    "motors", "robot",     "simulator", "control",   "imu",    "safety",
      "commands", "gaits",  "estimator", "threads",   "telemetry", "solver", "security"};
  for (const auto& kv : root) {
    const auto name = keyName(kv.first);
    if (!sections.count(name)) errors.push_back(fmt::format("{}: {}: unknown section", path, name));
  }

  bool have_motors = false;
  try {
    c.motors = can::parse_motor_table(text, path);
    have_motors = true;
  } catch (const can::MotorConfigError& e) {
    errors.push_back(e.what());
  }
  const auto dir = std::filesystem::path(path).parent_path().string();
  parseRobot(root, path, dir.empty() ? "." : dir, c, errors);
  parseDaemonSections(root, path, c, errors);

  if (have_motors) {
    applyBusOverrides(c, bus_overrides, errors);
    for (const auto& load : can::compute_bus_load(c.motors, c.control.rate_hz)) {
      if (load.over_limit())
        errors.push_back(fmt::format("{}: buses ({}): over its load budget of {:.0f} %: {}", path,
                                     load.bus, 100.0 * load.limit, can::describe(load)));
    }
  }

  if (have_motors && !c.robot.urdf_path.empty()) {
    try {
      const auto model = dynamics::buildModelFromUrdf(c.robot.urdf_path);
      bindToModel(c, model, errors);
    } catch (const std::exception& e) {
      errors.push_back(
          fmt::format("{}: robot.urdf: cannot load {}: {}", path, c.robot.urdf_path, e.what()));
    }
  }
  if (!errors.empty()) throw DaemonConfigError(std::move(errors));
  return c;
}

ControlCoreConfig makeControlCoreConfig(const DaemonConfig& c, const dynamics::Model& model) {
  ControlCoreConfig cc;
  cc.joint_impedance = c.control.mode == ControlMode::JointImpedance;
  cc.impedance_kp = c.control.impedance_kp;
  cc.impedance_kd = c.control.impedance_kd;
  cc.hold_kp = c.control.hold_kp;
  cc.hold_kd = c.control.hold_kd;
  for (int j = 0; j < kNumJoints; ++j)
    cc.evaluator.torque_limit[j] =
        c.control.torque_limit > 0.0 ? c.control.torque_limit : model.effort_limit[j];
  cc.evaluator.max_policy_age_ns = static_cast<std::int64_t>(c.safety.max_policy_age_s * 1e9);
  auto& s = cc.safety;
  s.motor_timeout_ns = static_cast<std::int64_t>(c.safety.motor_timeout_s * 1e9);
  s.imu_timeout_ns = static_cast<std::int64_t>(c.imu.timeout_s * 1e9);
  s.max_temperature_c = c.safety.max_temperature_c;
  s.joint_limit_margin = c.safety.joint_limit_margin;
  s.max_tilt_rad = c.safety.max_tilt_rad;
  s.stand_up_duration_ns = static_cast<std::int64_t>(c.safety.stand_up_duration_s * 1e9);
  s.sit_down_duration_ns = static_cast<std::int64_t>(c.safety.sit_down_duration_s * 1e9);
  s.pd_kp = c.safety.pd_kp;
  s.pd_kd = c.safety.pd_kd;
  s.damping_kd = c.safety.damping_kd;
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& name = model.joint_names[j];
    double lo = model.lower_position_limit[j], hi = model.upper_position_limit[j];
    if (const auto it = c.safety.joint_limits.find(name); it != c.safety.joint_limits.end()) {
      lo = it->second[0];
      hi = it->second[1];
    }
    s.joint_lower[j] = lo;
    s.joint_upper[j] = hi;
    s.standing_pose[j] = c.robot.standing_joints.at(name);
    const auto sit = c.safety.sitting_joints.find(name);
    s.sitting_pose[j] = sit != c.safety.sitting_joints.end() ? sit->second : s.standing_pose[j];
  }
  cc.estimator.dt = 1.0 / c.control.rate_hz;
  cc.estimator.imu_frame = c.robot.imu_link;
  cc.estimator.foot_frames = c.robot.feet;
  cc.estimator.ground_height = c.robot.foot_radius;  // a standing foot's frame is this high
  cc.estimator.gravity = model.gravity.norm();
  const RobotScale scale = robotScale(model, standingState(c, model).head(model.nq), c.robot.feet);
  const EstimatorSettings e = estimatorSettingsFor(c.estimator, scale.leg_length);
  cc.estimator.contact_force_ratio = e.contact_force_ratio;
  cc.estimator.accel_noise = e.accel_noise;
  cc.estimator.foot_stance_noise = e.foot_stance_noise;
  cc.estimator.foot_swing_noise = e.foot_swing_noise;
  cc.estimator.foot_position_noise = e.foot_position_noise;
  cc.estimator.foot_velocity_noise = e.foot_velocity_noise;
  cc.estimator.foot_height_noise = e.foot_height_noise;
  return cc;
}

dds::CommandLimits commandLimitsFor(double h, double g) {
  // Froude scaling: speeds with √(g·h), times with √(h/g), lengths with h. The factors put a
  // robot of h = 0.285 m near 1 m/s forward, 0.5 m/s sideways, 1.5 rad/s, 0.2..1 s steps.
  dds::CommandLimits k;
  const double speed = std::sqrt(g * h), time = std::sqrt(h / g);
  k.max_forward_speed = 0.6 * speed;
  k.max_lateral_speed = 0.3 * speed;
  k.max_yaw_rate = 0.25 / time;
  k.min_step_period = 1.2 * time;
  k.max_step_period = 6.0 * time;
  k.min_step_height = 0.0;
  k.max_step_height = 0.5 * h;
  k.min_body_height = 0.5 * h;
  k.max_body_height = 1.4 * h;
  return k;
}

GaitDefaults gaitDefaultsFor(double h, double g) {
  GaitDefaults d;
  d.step_period = 3.0 * std::sqrt(h / g);
  d.step_height = 0.385 * h;  // blind steps of 0.2 leg lengths need the lift (0.28 h stubbed)
  d.body_height = h;
  d.max_step = 0.7 * h;
  return d;
}

EstimatorSettings estimatorSettingsFor(const EstimatorSettings& given, double leg_length) {
  EstimatorSettings e = given;
  const auto derive = [&](double& value, double per_length) {
    if (value < 0.0) value = per_length * leg_length;
  };
  derive(e.foot_stance_noise, 0.005);
  derive(e.foot_swing_noise, 25.0);
  derive(e.foot_position_noise, 0.012);
  derive(e.foot_velocity_noise, 0.12);
  derive(e.foot_height_noise, 0.012);
  return e;
}

Eigen::VectorXd standingState(const DaemonConfig& config, const dynamics::Model& model) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(model.nq + model.nv);
  x.head(model.nq) = dynamics::neutral(model);
  x[2] = config.robot.standing_height;
  for (int j = 0; j < model.nj(); ++j) {
    const auto it = config.robot.standing_joints.find(model.joint_names[j]);
    if (it == config.robot.standing_joints.end())
      throw std::invalid_argument("no standing angle for joint " + model.joint_names[j]);
    x[7 + j] = it->second;
  }
  return x;
}

dynamics::Model buildRobotModel(const DaemonConfig& config) {
  dynamics::Model model = dynamics::buildModelFromUrdf(config.robot.urdf_path);
  model.armature.tail(model.nj()).setConstant(config.robot.armature);
  return model;
}

}  // namespace quadmpc::daemon
