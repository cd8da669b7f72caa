#include "config_writer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

namespace quadmpc::setup {
namespace {

// Rounded for a human to read: four significant digits.
std::string num(double v) {
  return fmt::format("{:.4g}", v);
}
std::string angle(double v) {
  return fmt::format("{:.4f}", std::abs(v) < 5e-5 ? 0.0 : v);
}

class Yaml {
 public:
  void comment(const std::string& text) { out_ << "# " << text << "\n"; }
  void line(const std::string& text) { out_ << text << "\n"; }
  void blank() { out_ << "\n"; }
  void key(int indent, const std::string& name, const std::string& value,
           const std::string& why = "") {
    std::string text = std::string(indent, ' ') + name + ": " + value;
    if (!why.empty())
      text += std::string(std::max<int>(1, 34 - int(text.size())), ' ') + "# " + why;
    out_ << text << "\n";
  }
  std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

struct Gains {
  double value, wanted;
  bool clamped;
};

Gains clampGain(double v, double hi) {
  return {std::min(v, hi), v, v > hi};
}

}  // namespace

ConfigText writeConfig(const dynamics::Model& model, const QuadrupedLayout& layout,
                       const LegPoses& poses, const RobotSize& size, const MotorChoice& motor,
                       const RobotDescription& robot) {
  ConfigText result;
  auto& notes = result.notes;
  const can::MotorSpec& m = *motor.spec;
  const double L = size.length_ratio, T = size.time_ratio, M = size.mass_ratio,
               Tq = size.torque_ratio;
  const double h = poses.body_height;

  // Torque: the URDF's effort where it is real, never beyond the motor's peak or MIT range.
  double torque_limit =
      std::min(m.peak_torque > 0.0 ? m.peak_torque : m.ranges.torque, m.ranges.torque);
  std::string torque_from = fmt::format("{} peak", m.model);
  for (int j = 0; j < model.nj(); ++j) {
    if (realLimits(model, j).effort && model.effort_limit[j] < torque_limit) {
      torque_limit = model.effort_limit[j];
      torque_from = fmt::format("the URDF's effort limit of {}", model.joint_names[j]);
    }
  }
  const Gains pd_kp = clampGain(250.0 * Tq, m.ranges.kp_max),
              pd_kd = clampGain(3.0 * Tq * T, m.ranges.kd_max);
  const Gains damp_kd = clampGain(2.0 * Tq * T, m.ranges.kd_max);
  const Gains hold_kp = clampGain(20.0 * Tq, m.ranges.kp_max),
              hold_kd = clampGain(0.5 * Tq * T, m.ranges.kd_max);
  for (const auto& [name, g] : {std::pair{"safety.pd_kp", pd_kp}, std::pair{"safety.pd_kd", pd_kd},
                                std::pair{"safety.damping_kd", damp_kd}}) {
    if (g.clamped) {
      notes.push_back(
          fmt::format("{} is capped at {}'s MIT range ({}), below the {} that scaling from "
                      "the reference asks for",
                      name, m.model, num(g.value), num(g.wanted)));
    }
  }
  const double armature = m.rotor_inertia > 0.0 ? m.rotor_inertia : 0.01 * M * L * L;
  if (!(m.rotor_inertia > 0.0)) {
    notes.push_back("robot.armature: the catalogue has no rotor inertia for " +
                    std::string(m.model) + "; scaled the reference's 0.01 kg m^2 by m L^2");
  }
  // The reference's gait period, unscaled: scaled with sqrt(L) it put the trot's speed 17-20 %
  // off on three robots of three sizes (pico, lynx, bison, config/robots/*/README.md), while
  // 0.5 s left pico at +6 %, bison at -8 %, q12 at +4 % and lynx at +16 % (tuned to 0.6 s).
  const double step_period = 0.5;
  const double dt = 0.01;
  // The horizon is a time, scaled like one from q12's 50 knots (never shorter): bison trotted
  // 21 % slow with 50 knots at 0.5 s and 8 % slow with 62.
  const int knots = std::max(50, static_cast<int>(std::lround(50.0 * T)));
  const LegGeometry& geometry = size.geometry;
  const double max_body_height =
      std::min(1.4 * h, geometry.hip_below_base + 0.95 * size.leg_length + robot.foot_radius);

  Yaml y;
  y.comment(
      fmt::format("{}: written by quadmpc-setup from {}.", robot.name, robot.urdf_from_config));
  y.comment(
      fmt::format("{:.2f} kg, legs {:.3f} m (thigh {:.3f} + shank {:.3f}), standing {:.3f} m "
                  "high; {} motors.",
                  size.mass, size.leg_length, geometry.thigh, geometry.shank, h, m.model));
  y.comment(
      fmt::format("Size-dependent values are scaled from config/q12.yaml (12.72 kg, 0.426 m "
                  "legs) by dynamic similarity: lengths x{:.3f}, times x{:.3f}, torques x{:.3f}.",
                  L, T, Tq));
  y.comment("Check `quadmpcd --config THIS --check`; key reference: config/examples/.");
  y.comment(
      "FILL IN before the robot moves: each motor's can_id, master_id, sign and zero_offset,");
  y.comment("and each bus's spec (the SocketCAN interface). The values below are placeholders.");
  y.blank();
  y.comment("One bus per leg; 3 motors x (command + feedback) at 1 kHz is ~81 % of 1 Mbit/s at");
  y.comment("worst-case bit stuffing, so the load limit is 85 % (real frames stuff far less).");
  y.line("buses:");
  for (int i = 0; i < 4; ++i) {
    y.line(fmt::format("  - name: {}", layout.legs[i].name));
    y.line(fmt::format("    spec: can{}         # PLACEHOLDER: the leg's CAN interface", i));
    y.line("    bitrate: 1000000");
    y.line("    load_limit: 0.85");
  }
  y.blank();
  y.comment(fmt::format("{} ({}): {}.", m.model, m.family, motor.reason));
  y.line("motors:");
  for (const Leg& leg : layout.legs) {
    for (int k = 0; k < 3; ++k) {
      y.line(fmt::format("  - joint: {}", leg.joint_names[k]));
      y.line(fmt::format("    bus: {}", leg.name));
      y.line(fmt::format("    can_id: 0x{:02X}       # PLACEHOLDER", k + 1));
      if (m.reply_format == can::MitReplyFormat::kCubeMars) {
        // AK drivers reply on 0x000 with their driver ID in byte 0 (transport/can/README.md).
        y.line("    master_id: 0x00    # the AK drivers' reply ID: check it with candump");
      } else {
        y.line(fmt::format("    master_id: 0x{:02X}    # PLACEHOLDER", 0x11 + k));
      }
      y.line(fmt::format("    model: {}", m.model));
      y.line("    sign: 1             # PLACEHOLDER: -1 where the motor turns against the joint");
      y.line("    zero_offset: 0.0    # PLACEHOLDER: motor reading at joint angle 0, rad");
      y.line("    gear_ratio: 1.0");
    }
  }
  y.blank();
  y.comment("The robot's description, for quadmpcd and the simulator (tools/sim/README.md).");
  y.line("robot:");
  y.key(2, "urdf", robot.urdf_from_config, "relative to this file");
  y.key(2, "imu_link", robot.imu_link);
  std::string feet;
  for (const Leg& leg : layout.legs) feet += (feet.empty() ? "" : ", ") + leg.foot;
  y.key(2, "feet", "[" + feet + "]", "front-left, front-right, hind-left, hind-right");
  y.key(2, "armature", num(armature), fmt::format("kg m^2 reflected rotor inertia ({})", m.model));
  y.key(2, "foot_radius", num(robot.foot_radius), "m: a standing foot frame is this high");
  if (robot.has_package_uris) {
    y.comment("  The URDF names its meshes package://...; list the folders that hold the packages");
    y.comment("  (relative to this file) so the simulator can use them:");
    y.line("  # mesh_search_path: [../share]");
  }
  y.line(fmt::format("  # Feet under the hips, knees {}, by inverse kinematics (quadmpc-setup).",
                     poses.knee_bends[0] == poses.knee_bends[2]
                         ? poses.knee_bends[0]
                         : "front " + poses.knee_bends[0] + ", hind " + poses.knee_bends[2]));
  y.line("  standing_pose:");
  y.line(fmt::format("    base_position: [0.0, 0.0, {:.4f}]", h));
  y.line("    base_orientation_xyzw: [0.0, 0.0, 0.0, 1.0]");
  y.line("    joints:");
  for (const Leg& leg : layout.legs) {
    for (int k = 0; k < 3; ++k)
      y.line(fmt::format("      {}: {}", leg.joint_names[k], angle(poses.standing[leg.joints[k]])));
  }
  y.blank();
  y.comment("quadmpc-sim: the MuJoCo simulator standing in for the robot (tools/sim/README.md).");
  y.line(R"(simulator:
  timestep: 0.001
  friction: 0.8
  initial_height_offset: 0.0
  ground_truth_rate_hz: 500
  imu:
    rate_hz: 1000
    gyro_noise: 0.002
    accel_noise: 0.02
    orientation_noise: 0.001
    gyro_bias: [0.001, -0.0005, 0.0008]
    accel_bias: [0.02, -0.01, 0.03]
    seed: 1
  motors:
    pd_rate_hz: 10000
    can_timeout_s: 0.1
    torque_limit: 0
    ambient_c: 25)");
  y.blank();
  y.comment("---- quadmpcd (daemon/README.md; config/examples/quadmpcd-commented.yaml).");
  y.line("control:");
  y.key(2, "mode", "torque");
  y.key(2, "rate_hz", "1000");
  y.key(2, "impedance_kp", num(hold_kp.value), "N m/rad, joint_impedance only");
  y.key(2, "impedance_kd", num(hold_kd.value), "N m s/rad");
  y.key(2, "hold_kp", num(hold_kp.value), "the drivers' PD if commands stop a while");
  y.key(2, "hold_kd", num(hold_kd.value));
  y.key(2, "torque_limit", num(torque_limit), "N m, from " + torque_from);
  y.blank();
  y.line(R"(imu:
  source: dds
  topic: rt/imu
  timeout_s: 0.05)");
  y.blank();
  y.line("safety:");
  y.key(2, "motor_timeout_s", "0.005");
  y.key(2, "max_temperature_c", "80.0");
  y.key(2, "joint_limit_margin", "0.15", "rad beyond the URDF limits still tolerated");
  y.key(2, "max_tilt_rad", "0.8");
  y.key(2, "max_policy_age_s", "0.05");
  y.key(2, "stand_up_duration_s", "2.0");
  y.key(2, "sit_down_duration_s", "2.0");
  y.key(2, "pd_kp", num(pd_kp.value), "N m/rad, stand-up / sit-down joint PD");
  y.key(2, "pd_kd", num(pd_kd.value), "N m s/rad");
  y.key(2, "damping_kd", num(damp_kd.value), "DAMPING: kp = 0, kd > 0");
  y.key(2, "shutdown_damping_s", "0.3");
  std::vector<std::string> placeholder_limits;
  for (const Leg& leg : layout.legs) {
    for (int k = 0; k < 3; ++k) {
      if (!realLimits(model, leg.joints[k]).position)
        placeholder_limits.push_back(leg.joint_names[k]);
    }
  }
  if (!placeholder_limits.empty()) {
    // quadmpcd needs finite limits for every joint: where the URDF has none (continuous) the
    // guess below is in force; where it has a placeholder (+-10 rad) the guess is offered only.
    y.comment(
        "  The URDF gives these joints no real position limits (continuous, or a placeholder");
    y.comment("  such as +-10 rad). GUESSED: 1 rad beyond the standing and sitting poses; measure");
    y.comment("  the hard stops and set them here.");
    bool any_infinite = false;
    for (const auto& j : placeholder_limits) {
      any_infinite = any_infinite || !std::isfinite(model.upper_position_limit[model.jointId(j)]) ||
                     !std::isfinite(model.lower_position_limit[model.jointId(j)]);
    }
    y.line(any_infinite ? "  joint_limits:" : "  # joint_limits:");
    for (const auto& j : placeholder_limits) {
      const int id = model.jointId(j);
      const bool infinite = !std::isfinite(model.upper_position_limit[id]) ||
                            !std::isfinite(model.lower_position_limit[id]);
      const double lo = std::min(poses.standing[id], poses.sitting[id]) - 1.0;
      const double hi = std::max(poses.standing[id], poses.sitting[id]) + 1.0;
      y.line(fmt::format("  {}   {}: [{}, {}]", infinite ? " " : "#", j, angle(lo), angle(hi)));
    }
    notes.push_back(
        fmt::format("{} joint(s) have no real position limits in the URDF: safety.joint_limits "
                    "holds guesses; measure the hard stops",
                    placeholder_limits.size()));
  }
  y.line("  sitting_pose:               # rad, folded with the feet under the hips");
  for (const Leg& leg : layout.legs) {
    for (int k = 0; k < 3; ++k)
      y.line(fmt::format("    {}: {}", leg.joint_names[k], angle(poses.sitting[leg.joints[k]])));
  }
  y.blank();
  y.line("commands:");
  y.key(2, "max_forward_speed", num(1.0 * T), "m/s");
  y.key(2, "max_lateral_speed", num(0.5 * T), "m/s");
  y.key(2, "max_yaw_rate", num(1.5 / T), "rad/s");
  y.key(2, "min_step_period", "0.2", "s");
  y.key(2, "max_step_period", "1.0");
  y.key(2, "min_duty_factor", "0.2");
  y.key(2, "max_duty_factor", "1.0");
  y.key(2, "min_step_height", "0.0");
  y.key(2, "max_step_height", num(0.15 * L), "m");
  y.key(2, "min_body_height", num(0.53 * h), "m");
  y.key(2, "max_body_height", num(max_body_height), "m, within the legs' reach");
  y.key(2, "velocity_timeout_s", "0.5");
  y.key(2, "velocity_decay_s", "0.2");
  y.blank();
  y.line("gaits:");
  y.key(2, "default", "trot");
  y.key(2, "step_period", num(step_period),
        "s, one full cycle: the reference's; tune it if the trot's speed is off");
  y.key(2, "duty_factor", "0.6");
  y.key(2, "step_height", num(0.11 * L), "m: lifts over blind steps of 0.2 leg lengths");
  y.key(2, "body_height", fmt::format("{:.4f}", h), "m, the standing pose's");
  y.key(2, "capture_gain", "-1", "s; negative: sqrt(h/g)");
  y.key(2, "max_step", num(0.2 * L), "m, longest step from under the hip");
  y.blank();
  y.line("estimator:");
  y.key(2, "contact_force_ratio", "0.48", "of m g / 4: a stance foot's confirmed load");
  y.key(2, "accel_noise", "0.5", "m/s^2");
  y.key(2, "foot_stance_noise", num(0.002 * L), "m/sqrt(s)");
  y.key(2, "foot_swing_noise", "10.0", "m/sqrt(s)");
  y.key(2, "foot_position_noise", num(0.005 * L), "m");
  y.key(2, "foot_velocity_noise", num(0.05 * T), "m/s");
  y.key(2, "foot_height_noise", num(0.005 * L), "m");
  y.blank();
  y.line(R"(threads:
  control: { priority: 80, cpu: 1 }
  io: { priority: 40, cpu: 0 }
  solver: { priority: 60, cpu: 1 }
  lock_memory: true

telemetry:
  joint_states_rate_hz: 200
  status_rate_hz: 20
  odometry_rate_hz: 100
  dds_domain: -1)");
  y.blank();
  y.comment(
      "The whole-body MPC. Weights keep each term's share of the cost at this robot's scale.");
  y.line("solver:");
  y.key(2, "knots", std::to_string(knots),
        fmt::format("{:.2f} s: q12's 0.5 s, longer by sqrt(L) on larger robots", knots * dt));
  y.key(2, "dt", num(dt));
  y.key(2, "iterations", "1");
  y.key(2, "threads", "1");
  y.key(2, "rate_hz", "100");
  y.key(2, "max_duty_cycle", "0.8");
  y.key(2, "friction_coefficient", "0.7");
  y.line("  weights:");
  y.key(4, "base_position", num(100.0 / (L * L)));
  y.key(4, "base_orientation", "100.0");
  y.key(4, "base_linear_velocity", num(10.0 / L));
  y.key(4, "base_angular_velocity", num(10.0 * L));
  y.key(4, "joint_position", "1.0");
  y.key(4, "joint_velocity", num(0.1 * L));
  y.key(4, "torque", num(1e-3 / (Tq * Tq)));
  y.key(4, "contact_force", num(0.01 / (M * M)));
  y.key(4, "swing_foot", num(1000.0 / (L * L)));
  y.key(4, "friction_cone", num(10.0 / (M * M)));
  y.key(4, "terminal_scale", "10.0");
  result.yaml = y.str();
  notes.insert(notes.end(), motor.notes.begin(), motor.notes.end());
  return result;
}

}  // namespace quadmpc::setup
