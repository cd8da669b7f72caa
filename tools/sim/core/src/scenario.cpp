#include "quadmpc/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::sim {
namespace {

struct Where {
  const std::string& source;
  std::string path;
  [[noreturn]] void fail(const std::string& what) const {
    throw ScenarioError(source + ": " + path + ": " + what);
  }
};

double number(const YAML::Node& node, const std::string& key, const Where& where,
              std::optional<double> fallback, double min, double max) {
  const YAML::Node value = node[key];
  if (!value.IsDefined()) {
    if (!fallback) Where{where.source, where.path + "." + key}.fail("missing");
    return *fallback;
  }
  double x = 0.0;
  try {
    x = value.as<double>();
  } catch (const YAML::Exception&) {
    Where{where.source, where.path + "." + key}.fail("expected a number");
  }
  if (!std::isfinite(x) || x < min || x > max) {
    std::ostringstream what;
    what << "must be within [" << min << ", " << max << "]";
    Where{where.source, where.path + "." + key}.fail(what.str());
  }
  return x;
}

Eigen::Vector3d vector3(const YAML::Node& node, const std::string& key, const Where& where) {
  const YAML::Node value = node[key];
  if (!value.IsDefined()) return Eigen::Vector3d::Zero();
  if (!value.IsSequence() || value.size() != 3) {
    Where{where.source, where.path + "." + key}.fail("expected a list of 3 numbers");
  }
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = value[i].as<double>();
    } catch (const YAML::Exception&) {
      Where{where.source, where.path + "." + key}.fail("expected a list of 3 numbers");
    }
  }
  if (!v.allFinite()) Where{where.source, where.path + "." + key}.fail("must be finite");
  return v;
}

std::string text(const YAML::Node& node, const std::string& key, const Where& where) {
  const YAML::Node value = node[key];
  if (!value.IsDefined() || !value.IsScalar()) {
    Where{where.source, where.path + "." + key}.fail("missing or not a string");
  }
  return value.as<std::string>();
}

std::size_t motor_index(const YAML::Node& node, const SimConfig& config, const Where& where) {
  const std::string joint = text(node, "joint", where);
  const int index = config.motors.find_joint(joint);
  if (index < 0) Where{where.source, where.path + ".joint"}.fail("no motor drives '" + joint + "'");
  return static_cast<std::size_t>(index);
}

can::MotorStatus error_code(const YAML::Node& node, const Where& where) {
  const YAML::Node value = node["code"];
  if (!value.IsDefined()) return can::MotorStatus::kOverCurrent;
  const std::string name = value.as<std::string>();
  for (std::uint8_t nibble = 0x8; nibble <= 0xE; ++nibble) {
    const auto status = static_cast<can::MotorStatus>(nibble);
    if (name == can::to_string(status)) return status;
  }
  try {
    const int n = value.as<int>();
    if (n >= 0x8 && n <= 0xE) return static_cast<can::MotorStatus>(n);
  } catch (const YAML::Exception&) {
  }
  Where{where.source, where.path + ".code"}.fail(
      "expected an error name (over-current, ...) or a DaMiao error code 8..14, got '" + name +
      "'");
}

template <class Enum>
Enum enum_by_name(const YAML::Node& node, const std::string& key, Enum fallback, std::uint8_t count,
                  const Where& where) {
  const YAML::Node value = node[key];
  if (!value.IsDefined()) return fallback;
  const std::string name = value.as<std::string>();
  for (std::uint8_t i = 0; i < count; ++i) {
    if (name == dds::to_string(static_cast<Enum>(i))) return static_cast<Enum>(i);
  }
  Where{where.source, where.path + "." + key}.fail("unknown name '" + name + "'");
}

void read_repeat(const YAML::Node& body, ScenarioEvent& e, const Where& where) {
  e.repeat_hz = number(body, "repeat_hz", where, 0.0, 0.0, 1000.0);
  e.until = number(body, "until", where, e.at, e.at, 1e9);
}

dds::Velocity read_velocity(const YAML::Node& body, const Where& where) {
  dds::Velocity v;
  v.vx = number(body, "vx", where, 0.0, -100.0, 100.0);
  v.vy = number(body, "vy", where, 0.0, -100.0, 100.0);
  v.yaw_rate = number(body, "yaw_rate", where, 0.0, -100.0, 100.0);
  return v;
}

ScenarioEvent parse_event(const YAML::Node& node, const SimConfig& config, const Where& where) {
  if (!node.IsMap()) where.fail("expected a mapping with 'at' and one event kind");
  ScenarioEvent e;
  e.at = number(node, "at", where, std::nullopt, 0.0, 1e9);
  std::vector<std::string> kinds;
  for (const auto& entry : node) {
    const std::string key = entry.first.as<std::string>();
    if (key != "at") kinds.push_back(key);
  }
  if (kinds.size() != 1) where.fail("expected exactly one event kind besides 'at'");
  const std::string& kind = kinds.front();
  const YAML::Node body = node[kind];
  const Where inner{where.source, where.path + "." + kind};
  if (kind != "stop" && !body.IsMap()) inner.fail("expected a mapping");
  if (kind == "push") {
    e.kind = EventKind::kPush;
    e.force = vector3(body, "force", inner);
    e.torque = vector3(body, "torque", inner);
    e.duration = number(body, "duration", inner, std::nullopt, 0.0, 1e6);
  } else if (kind == "payload") {
    e.kind = EventKind::kPayload;
    e.mass = number(body, "mass", inner, std::nullopt, -1e3, 1e3);
  } else if (kind == "motor_silent") {
    e.kind = EventKind::kMotorSilent;
    e.motor = motor_index(body, config, inner);
    e.silent = !body["silent"].IsDefined() || body["silent"].as<bool>();
  } else if (kind == "motor_error") {
    e.kind = EventKind::kMotorError;
    e.motor = motor_index(body, config, inner);
    e.error = error_code(body, inner);
  } else if (kind == "motor_heat") {
    e.kind = EventKind::kMotorHeat;
    e.motor = motor_index(body, config, inner);
    // The feedback frame carries each temperature as one byte of whole degrees.
    if (body["rotor_c"].IsDefined())
      e.rotor_c = number(body, "rotor_c", inner, std::nullopt, 0.0, 255.0);
    if (body["mos_c"].IsDefined()) e.mos_c = number(body, "mos_c", inner, std::nullopt, 0.0, 255.0);
    if (!e.rotor_c && !e.mos_c) inner.fail("expected rotor_c, mos_c or both");
  } else if (kind == "frame_loss") {
    e.kind = EventKind::kFrameLoss;
    const std::string bus = text(body, "bus", inner);
    const int index = config.motors.find_bus(bus);
    if (index < 0) Where{inner.source, inner.path + ".bus"}.fail("no bus named '" + bus + "'");
    e.bus = static_cast<std::size_t>(index);
    e.probability = number(body, "probability", inner, std::nullopt, 0.0, 1.0);
  } else if (kind == "gait_command") {
    e.kind = EventKind::kGaitCommand;
    e.gait.mode = enum_by_name(body, "mode", dds::Mode::kStand, dds::kModeCount, inner);
    e.gait.gait = enum_by_name(body, "gait", dds::Gait::kStand, dds::kGaitCount, inner);
    // Unset parameters are sent as 0, which the daemon reads as its configured default.
    e.gait.step_period = number(body, "step_period", inner, 0.0, 0.0, 100.0);
    e.gait.duty_factor = number(body, "duty_factor", inner, 0.0, 0.0, 1.0);
    e.gait.step_height = number(body, "step_height", inner, 0.0, 0.0, 10.0);
    e.gait.body_height = number(body, "body_height", inner, 0.0, 0.0, 10.0);
    e.velocity = read_velocity(body, inner);
    read_repeat(body, e, inner);
  } else if (kind == "cmd_vel") {
    e.kind = EventKind::kCmdVel;
    e.velocity = read_velocity(body, inner);
    read_repeat(body, e, inner);
  } else if (kind == "estop") {
    e.kind = EventKind::kEStop;
    e.engage = !body["engage"].IsDefined() || body["engage"].as<bool>();
    if (body["reason"].IsDefined()) e.reason = body["reason"].as<std::string>();
  } else if (kind == "render") {
    e.kind = EventKind::kRender;
    e.file = text(body, "file", inner);
    if (e.file.find("..") != std::string::npos || e.file.front() == '/') {
      Where{inner.source, inner.path + ".file"}.fail(
          "must be a file name inside the output folder");
    }
    e.view.width = static_cast<int>(number(body, "width", inner, e.view.width, 16, 4096));
    e.view.height = static_cast<int>(number(body, "height", inner, e.view.height, 16, 4096));
    e.view.distance = number(body, "distance", inner, e.view.distance, 0.05, 100.0);
    e.view.azimuth = number(body, "azimuth", inner, e.view.azimuth, -360.0, 360.0);
    e.view.elevation = number(body, "elevation", inner, e.view.elevation, -90.0, 90.0);
  } else if (kind == "stop") {
    e.kind = EventKind::kStop;
  } else {
    inner.fail(
        "unknown event kind (push, payload, motor_silent, motor_error, motor_heat, frame_loss, "
        "gait_command, cmd_vel, estop, render, stop)");
  }
  return e;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const SimConfig& config,
                        const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source + ": " + e.what());
  }
  if (!root.IsMap()) throw ScenarioError(source + ": expected a mapping at the top");
  Scenario scenario;
  try {
    if (root["name"].IsDefined()) scenario.name = root["name"].as<std::string>();
    if (root["duration"].IsDefined()) {
      scenario.duration = number(root, "duration", Where{source, "scenario"}, 0.0, 0.0, 1e9);
    }
    const YAML::Node events = root["events"];
    if (events.IsDefined()) {
      if (!events.IsSequence()) throw ScenarioError(source + ": events: expected a list");
      for (std::size_t i = 0; i < events.size(); ++i) {
        scenario.events.push_back(
            parse_event(events[i], config, Where{source, "events[" + std::to_string(i) + "]"}));
      }
    }
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source + ": " + e.what());
  }
  std::stable_sort(scenario.events.begin(), scenario.events.end(),
                   [](const ScenarioEvent& a, const ScenarioEvent& b) { return a.at < b.at; });
  return scenario;
}

Scenario load_scenario(const std::string& path, const SimConfig& config) {
  std::ifstream in(path);
  if (!in) throw ScenarioError("cannot read scenario file '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), config, path);
}

ScenarioRunner::ScenarioRunner(Scenario scenario) : scenario_(std::move(scenario)) {
  for (const ScenarioEvent& e : scenario_.events) pending_.push_back({&e, e.at});
}

bool ScenarioRunner::has_render_events() const {
  return std::any_of(scenario_.events.begin(), scenario_.events.end(),
                     [](const ScenarioEvent& e) { return e.kind == EventKind::kRender; });
}

void ScenarioRunner::fire(const ScenarioEvent& e, Simulation& sim, CommandSink* commands,
                          FrameSink* frames) {
  switch (e.kind) {
    case EventKind::kPush:
      sim.set_trunk_wrench(e.force, e.torque);
      push_ends_ = sim.time() + e.duration;
      break;
    case EventKind::kPayload:
      sim.add_trunk_payload(e.mass);
      break;
    case EventKind::kMotorSilent:
      sim.set_motor_silent(e.motor, e.silent);
      break;
    case EventKind::kMotorError:
      sim.inject_motor_error(e.motor, e.error);
      break;
    case EventKind::kMotorHeat:
      sim.set_motor_temperatures(e.motor, e.rotor_c, e.mos_c);
      break;
    case EventKind::kFrameLoss:
      sim.set_frame_loss(e.bus, e.probability);
      break;
    case EventKind::kGaitCommand:
      if (commands != nullptr) commands->gait_command(e.gait, e.velocity);
      break;
    case EventKind::kCmdVel:
      if (commands != nullptr) commands->cmd_vel(e.velocity);
      break;
    case EventKind::kEStop:
      if (commands != nullptr) commands->estop(e.engage, e.reason);
      break;
    case EventKind::kRender:
      if (frames != nullptr) frames->render(e.file, e.view);
      break;
    case EventKind::kStop:
      break;
  }
}

bool ScenarioRunner::advance(Simulation& sim, CommandSink* commands, FrameSink* frames) {
  const double now = sim.time() + 1e-9;
  if (push_ends_ >= 0.0 && now >= push_ends_) {
    sim.set_trunk_wrench(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
    push_ends_ = -1.0;
  }
  bool keep_running = !(scenario_.duration && now >= *scenario_.duration);
  for (Pending& p : pending_) {
    if (p.event == nullptr || now < p.next) continue;
    fire(*p.event, sim, commands, frames);
    if (p.event->kind == EventKind::kStop) keep_running = false;
    if (p.event->repeat_hz > 0.0 && p.next + 1.0 / p.event->repeat_hz <= p.event->until + 1e-9) {
      p.next += 1.0 / p.event->repeat_hz;
    } else {
      p.event = nullptr;  // done
    }
  }
  return keep_running;
}

}  // namespace quadmpc::sim
