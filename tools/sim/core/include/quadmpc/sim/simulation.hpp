#pragma once
// The simulated robot at its hardware boundary: MuJoCo physics of the config's URDF, and every
// motor of the motor table as a transport/can MotorEmulator answering real DaMiao frames on its
// configured bus. Whoever drives the Simulation decides the pacing: the quadmpc-sim program paces
// it to the wall clock (or runs it flat out), tests step it in lockstep with a controller.
//
//   Simulation sim(config);      // opens the buses, compiles the model, robot at the pose
//   sim.serve_buses();           // answer every frame pending now (repeat while waiting)
//   sim.step();                  // one physics step: emulators -> torques -> MuJoCo
//
// Frames are answered with the state of the last step, in motor units through the motor
// table's sign, zero offset and gear ratio; the 16/12-bit fields of the frames quantize what
// the controller sees, as on the robot.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "quadmpc/can/can_bus.hpp"
#include "quadmpc/can/candump_log.hpp"
#include "quadmpc/can/motor_emulator.hpp"
#include "quadmpc/sim/imu_model.hpp"
#include "quadmpc/sim/mujoco/collision_geometry.hpp"
#include "quadmpc/sim/mujoco/mujoco_model.hpp"
#include "quadmpc/sim/sim_config.hpp"

namespace quadmpc::sim {

struct GroundTruth {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // base, world frame
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // base -> world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();        // world frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // base frame
  std::vector<Eigen::Vector3d> foot_forces;  // ground on each foot, world frame, config order
  Eigen::VectorXd joint_positions;           // rad, motor-table order (what a video poses)
};

// What a step produced at its start time (the rates of the simulator: section).
struct StepOutputs {
  bool imu = false;           // imu_reading() is new
  bool ground_truth = false;  // ground_truth() is new
};

struct BusCounters {
  std::uint64_t frames_in = 0;      // frames received from the bus
  std::uint64_t replies = 0;        // feedback frames sent
  std::uint64_t dropped_in = 0;     // received frames discarded by the loss model
  std::uint64_t dropped_out = 0;    // replies discarded by the loss model
  std::uint64_t send_failures = 0;  // replies the bus did not take
  std::uint64_t corrupted = 0;      // replies sent with a random payload (FrameNoise)
  std::uint64_t foreign = 0;        // frames on IDs of no motor, sent (FrameNoise)
  std::uint64_t impostors = 0;      // second replies on a motor's IDs (FrameNoise)
};

// What a noisy bus does to the motors' side of the traffic besides losing it, per reply with
// these probabilities:
// - corrupt: its 8 payload bytes replaced by random ones (a driver's firmware fault, or a bit
//   error past the CRC); most then fail the ID nibble or status check;
// - impostor: a second reply after it on the same ID, with its byte 0 (status and ID nibble)
//   and temperatures but random position, velocity and torque: another motor configured with
//   the same IDs. Only the position's plausibility can tell it apart;
// - foreign: a frame of another device after it (a random standard ID that no motor of the bus
//   uses, random payload).
struct FrameNoise {
  double corrupt = 0.0;
  double impostor = 0.0;
  double foreign = 0.0;
};

class Simulation {
 public:
  // Throws SimConfigError (config does not fit the URDF), UrdfError (also: a foot with no
  // collision geometry and no robot.foot_radius), can::CanOpenError. Warnings about the robot's
  // collision geometry (dropped meshes and what replaced them) go to `warn`, by default to
  // stderr.
  explicit Simulation(const SimConfig& config, const WarningSink& warn = {});
  ~Simulation();

  double time() const;
  double timestep() const;

  // Answers every frame pending on any bus; returns how many frames it took from the buses.
  std::size_t serve_buses();
  // Advances the physics by one timestep.
  StepOutputs step();

  const ImuReading& imu_truth() const { return imu_truth_; }
  const ImuReading& imu_reading() const { return imu_reading_; }  // with noise and bias
  const GroundTruth& ground_truth() const { return ground_truth_; }
  GroundTruth compute_ground_truth() const;  // at the current state, any time
  // The same into `out`, reusing its storage (no allocation once foot_forces has its size).
  void compute_ground_truth(GroundTruth& out) const;

  // Joint angles (rad) and velocities in motor-table order.
  Eigen::VectorXd joint_positions() const;
  Eigen::VectorXd joint_velocities() const;
  // Torque the emulators apply, joint units, motor-table order.
  Eigen::VectorXd joint_torques() const;

  std::size_t motor_count() const { return motors_.size(); }
  const can::MotorEmulator& motor(std::size_t i) const { return motors_[i].emulator; }
  std::size_t bus_count() const { return buses_.size(); }
  const BusCounters& bus_counters(std::size_t bus) const { return buses_[bus].counters; }
  const std::string& bus_name(std::size_t bus) const { return buses_[bus].name; }
  int bus_native_handle(std::size_t bus) const { return buses_[bus].bus->native_handle(); }

  // Disturbances, for scenarios and tests.
  void set_trunk_wrench(const Eigen::Vector3d& force_world, const Eigen::Vector3d& torque_world);
  void add_trunk_payload(double mass_kg);  // at the trunk's centre of mass; negative removes
  double trunk_mass() const;
  // A silent motor ignores the bus entirely (as if unplugged): no replies, and with no commands
  // its own CAN timeout disables it.
  void set_motor_silent(std::size_t motor, bool silent);
  void inject_motor_error(std::size_t motor, can::MotorStatus error);
  // Sets a motor's temperatures (°C; unset: unchanged). Its thermal model continues from there,
  // and above the emulator's limits the motor raises its over-temperature error.
  void set_motor_temperatures(std::size_t motor, std::optional<double> rotor_c,
                              std::optional<double> mos_c);
  void set_frame_loss(std::size_t bus, double probability);        // each way, independently
  void set_frame_noise(std::size_t bus, const FrameNoise& noise);  // probabilities in [0, 1]

  // Writes every frame received and sent, per bus, to directory/<bus name>.log in candump -l
  // format, stamped epoch_s + simulated time.
  void start_candump_logs(const std::string& directory, double epoch_s);
  void flush_logs();

  const mjModel& model() const { return *robot_.model; }
  const mjData& data() const { return *robot_.data; }
  mjData& mutable_data() { return *robot_.data; }  // for rendering; do not step it yourself
  int base_body() const { return robot_.base_body; }
  const SimConfig& config() const { return config_; }
  const std::string& base_link() const { return robot_.tree.root_link; }

 private:
  struct Motor {
    can::MotorConfig table;
    can::MotorEmulator emulator;
    int actuator = -1;
    int qpos = -1;
    int dof = -1;
    bool silent = false;
  };
  struct Bus {
    std::string name;
    std::string log_interface;
    std::unique_ptr<can::CanBus> bus;
    std::vector<std::size_t> motors;  // indices into motors_
    double loss = 0.0;
    FrameNoise noise;
    BusCounters counters;
    std::unique_ptr<std::ofstream> log_file;
    std::unique_ptr<can::CandumpWriter> log;
  };

  can::MotorTruth truth(const Motor& motor) const;
  bool lose(double probability);
  // Corrupts, duplicates or follows the reply replies_[n_replies] by another device's frame, as
  // bus.noise says; logs and counts what it sends (n_replies moves past it).
  void add_noise(Bus& bus, std::size_t& n_replies);
  void log_frame(Bus& bus, const can::CanFrame& frame);
  ImuReading compute_imu() const;

  SimConfig config_;
  MujocoRobot robot_;
  std::vector<Motor> motors_;
  std::vector<Bus> buses_;
  std::vector<int> foot_bodies_;
  int imu_body_ = -1;
  double base_mass_ = 0.0;
  Eigen::Matrix<double, 6, 1> trunk_wrench_ = Eigen::Matrix<double, 6, 1>::Zero();
  double next_imu_t_ = 0.0;
  double next_ground_truth_t_ = 0.0;
  ImuNoise imu_noise_;
  ImuReading imu_truth_;
  ImuReading imu_reading_;
  GroundTruth ground_truth_;
  std::mt19937_64 loss_rng_{12345};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double log_epoch_s_ = 0.0;
  std::array<can::CanFrame, 64> inbox_{};
  // A reply each for every motor of the bus, its duplicate and a foreign frame after it.
  std::array<can::CanFrame, 256> replies_{};
};

}  // namespace quadmpc::sim
