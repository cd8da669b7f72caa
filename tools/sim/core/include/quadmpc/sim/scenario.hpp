#pragma once
// Scenario files: timed events for a simulator run (format in tools/sim/README.md). Parsing
// throws ScenarioError naming the file, the event number and the key. ScenarioRunner applies
// the events to a Simulation as simulated time passes and hands commands to a CommandSink (the
// program sends them over DDS, as an operator would).
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "quadmpc/can/damiao_mit_codec.hpp"
#include "quadmpc/dds/commands.hpp"
#include "quadmpc/sim/offscreen_renderer.hpp"
#include "quadmpc/sim/sim_config.hpp"

namespace quadmpc::sim {

class Simulation;

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class EventKind {
  kPush,         // force (and torque) on the trunk, world frame, for a duration
  kPayload,      // mass added to the trunk (negative removes)
  kMotorSilent,  // a motor stops answering (silent: false brings it back)
  kMotorError,   // a motor reports an error code until cleared
  kMotorHeat,    // a motor's temperatures are set (its thermal model continues from there)
  kFrameLoss,    // each frame on a bus is lost with a probability, both ways
  kGaitCommand,  // quadmpc_msgs/GaitCommand on rt/quadmpc/gait_cmd
  kCmdVel,       // geometry_msgs/Twist on rt/cmd_vel
  kEStop,        // quadmpc_msgs/EStop on rt/quadmpc/estop
  kStop,         // ends the run
  kRender,       // an offscreen picture, written as PNG into the output folder
};

struct ScenarioEvent {
  double at = 0.0;  // s of simulated time
  EventKind kind = EventKind::kStop;
  // push
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double duration = 0.0;
  // payload
  double mass = 0.0;
  // motor_silent, motor_error, motor_heat
  std::size_t motor = 0;  // index into the motor table
  bool silent = true;
  can::MotorStatus error = can::MotorStatus::kOverCurrent;
  std::optional<double> rotor_c;  // motor_heat, °C; unset: unchanged
  std::optional<double> mos_c;
  // frame_loss
  std::size_t bus = 0;
  double probability = 0.0;
  // commands; repeated every 1/repeat_hz s until `until` when repeat_hz > 0
  dds::GaitParameters gait;
  dds::Velocity velocity;
  bool engage = true;
  std::string reason;
  double repeat_hz = 0.0;
  double until = 0.0;
  // render
  std::string file;
  RenderView view;
};

struct Scenario {
  std::string name;
  std::optional<double> duration;     // time limit, s
  std::vector<ScenarioEvent> events;  // sorted by time
};

Scenario parse_scenario(const std::string& yaml_text, const SimConfig& config,
                        const std::string& source);
Scenario load_scenario(const std::string& path, const SimConfig& config);

class CommandSink {
 public:
  virtual ~CommandSink() = default;
  virtual void gait_command(const dds::GaitParameters& gait, const dds::Velocity& velocity) = 0;
  virtual void cmd_vel(const dds::Velocity& velocity) = 0;
  virtual void estop(bool engage, const std::string& reason) = 0;
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void render(const std::string& file, const RenderView& view) = 0;
};

class ScenarioRunner {
 public:
  explicit ScenarioRunner(Scenario scenario);
  // Applies everything due at the simulation's current time. Returns false once a stop event
  // or the time limit is reached.
  bool advance(Simulation& sim, CommandSink* commands, FrameSink* frames = nullptr);
  bool has_render_events() const;
  const Scenario& scenario() const { return scenario_; }

 private:
  struct Pending {
    const ScenarioEvent* event;
    double next;  // next time it fires (commands repeat)
  };
  void fire(const ScenarioEvent& event, Simulation& sim, CommandSink* commands, FrameSink* frames);

  Scenario scenario_;
  std::vector<Pending> pending_;
  double push_ends_ = -1.0;
};

}  // namespace quadmpc::sim
