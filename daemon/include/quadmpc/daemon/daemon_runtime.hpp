#pragma once
// quadmpcd's threads: the 1 kHz control thread (ControlLoop: CAN feedback → ControlCore::tick →
// CAN commands, nothing else) and the non-real-time I/O thread (DDS in and out, telemetry to
// spdlog, systemd watchdog). They share only lock-free structures: the IMU and command
// mailboxes (I/O → control), the telemetry ring and the transition log (control → I/O), the
// policy handoff (the solver's seam, see PolicySource) and a few atomics.
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "quadmpc/can/motor_bus.hpp"
#include "quadmpc/daemon/control_core.hpp"
#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/estimate_mailbox.hpp"
#include "quadmpc/daemon/plan_preview.hpp"
#include "quadmpc/daemon/solver_thread.hpp"
#include "quadmpc/daemon/triple_buffer.hpp"
#include "quadmpc/dds/commands.hpp"

namespace quadmpc::daemon {

// The solver thread's output: the policy handoff (solver → control) and whether its latest
// solve failed (a NaN, or a problem it could not build): DAMPING while the MPC drives, no
// handover during the stand-up.
struct PolicySource {
  PolicyHandoff handoff;
  std::atomic<bool> solver_failure{false};
};

struct ImuMail {
  ImuSample sample;
  std::int64_t stamp_ns = 0;  // arrival, CLOCK_MONOTONIC
};

// Per-motor health as the control thread last saw it, for rt/quadmpc/status.
struct MotorSnapshot {
  std::uint8_t status_code = 0;
  float mos_temperature = 0.0f, rotor_temperature = 0.0f;
  std::int64_t last_reply_ns = 0;
};

// One bus's counters (transport/can BusStats), copied by the control thread.
struct BusSnapshot {
  std::uint64_t tx_frames = 0, rx_frames = 0;
  std::uint32_t tx_errors = 0, rx_errors = 0, bus_off = 0;
  // MotorBus: replies on our IDs that were dropped (undecodable, another motor's nibble, an
  // implausible position jump), of which the jumps; frames on IDs of no motor of ours.
  std::uint64_t rejected_replies = 0, implausible_jumps = 0, foreign_frames = 0;
};
inline constexpr std::size_t kMaxBuses = 8;

struct ControlSnapshot {
  std::int64_t t_ns = 0;
  SafetyState state = SafetyState::Off;
  std::array<MotorSnapshot, kNumJoints> motors{};  // model joint order
  std::int64_t lateness_max_ns = 0;                // since the previous snapshot
  std::int64_t lateness_sum_ns = 0;
  std::int64_t compute_max_ns = 0;
  std::int64_t compute_sum_ns = 0;
  std::uint32_t ticks = 0;
  std::uint64_t overruns = 0;                  // ticks whose deadline had passed when they finished
  std::array<BusSnapshot, kMaxBuses> buses{};  // in the order of the config's buses:
  // Replay on the log's clock: how long the loop has been waiting for the log's time to reach
  // its next tick, and on which bus (-1: not waiting). The log ended, stalled, or has no clock.
  std::int64_t replay_wait_ns = 0;
  int replay_waiting_bus = -1;
};

// Everything the threads share.
struct SharedState {
  PolicySource policy;
  TripleBuffer<ImuMail> imu;
  TripleBuffer<dds::CommandSnapshot> commands;         // I/O → control
  TripleBuffer<dds::CommandSnapshot> solver_commands;  // I/O → solver
  EstimateMailbox estimates;                           // control → solver
  SolveRing solves;                                    // solver → I/O
  TripleBuffer<PlanPreview> plan_preview;              // solver → I/O, for the viewers
  TelemetryRing telemetry;
  TripleBuffer<ControlSnapshot> control_status;
  std::atomic<std::uint64_t> heartbeat{0};  // bumps every control tick
  std::atomic<bool> stop{false};
  std::atomic<bool> io_ready{false};  // the I/O thread's DDS entities exist
  std::atomic<bool> stopped{false};   // the control thread disabled the motors and returned
};

class ControlLoop {
 public:
  // Opens every bus (throws on failure). The control core's transition log is drained by the
  // I/O thread through transitions().
  ControlLoop(const DaemonConfig& config, const dynamics::Model& model, SharedState& shared);
  // Replay on the log's time (quadmpcd --replay --replay-clock log): listen-only, with buses
  // that take replay clock frames (transport/can replay_clock.hpp), and run() ticks whenever
  // every bus's clock has reached the next tick's time, at that time, instead of sleeping on
  // CLOCK_MONOTONIC. The outcome then does not depend on the pace of the playback.
  struct OnLogClock {};
  ControlLoop(const DaemonConfig& config, const dynamics::Model& model, SharedState& shared,
              OnLogClock);

  // Runs until shared.stop, then damps for safety.shutdown_damping_s, disables the motors and
  // returns. Applies the thread's scheduling first (logged by the caller via `notes`).
  void run();

  // One tick at `now_ns` (also used by the allocation test). No allocation, no lock, no I/O
  // beyond the non-blocking CAN send/receive.
  void tick(std::int64_t now_ns, std::int64_t lateness_ns, bool shutting_down);

  TransitionLog& transitions() { return core_.safety().transitions(); }
  SafetyState state() { return core_.safety().state(); }
  const ControlCore& core() const { return core_; }
  const JointCommands& lastCommands() const { return *last_; }
  std::size_t busCount() const { return buses_.size(); }
  can::MotorBus& bus(std::size_t i) { return *buses_[i]; }
  void sendSpecial(can::SpecialCommand command);
  // Copies every bus's counters into the snapshot (control thread).
  void copyBusCounters(ControlSnapshot& out);
  // Listen-only (quadmpcd --replay, set before run()): the loop decodes, estimates and steps the
  // safety machine as usual but sends nothing, and arms the machine itself (see control_loop.cpp).
  // Until an IMU sample arrives, the estimator sees a level base at rest.
  void setListenOnly(bool on) {
    listen_only_ = on;
    if (on) inputs_.imu = level_imu_;
  }

 private:
  struct JointSlot {
    std::uint8_t bus = 0;
    std::uint8_t k = 0;  // index on the bus
  };
  SafetyRequest requestFrom(const dds::CommandSnapshot& c);
  ControlLoop(const DaemonConfig& config, const dynamics::Model& model, SharedState& shared,
              bool log_clock);
  void runOnLogClock();
  // Brings bus clocks to next_us (the first clock frames while next_us is kNoReplayClock);
  // returns the first bus still behind, or -1.
  int advanceBusClocks(std::int64_t next_us);
  // The per-tick statistics, and the snapshot every 10 ticks.
  void countTick(std::int64_t t_ns, std::int64_t lateness_ns, std::int64_t compute_ns);

  const DaemonConfig& config_;
  SharedState& shared_;
  ControlCore core_;
  std::vector<std::unique_ptr<can::MotorBus>> buses_;
  std::array<JointSlot, kNumJoints> slots_{};
  std::array<std::int64_t, kNumJoints> reply_stamp_{};    // the newest feedback's frame stamp
  std::array<std::int64_t, kNumJoints> reply_tick_ns_{};  // the tick that received it
  std::vector<std::vector<can::MitCommand>> bus_commands_;
  ControlInputs inputs_;
  const JointCommands* last_ = nullptr;
  bool motors_enabled_ = false;
  std::uint64_t last_command_seq_ = 0;
  bool last_estop_latched_ = false;
  ControlSnapshot stats_;
  std::int64_t period_ns_ = 1'000'000;
  bool listen_only_ = false;
  bool log_clock_ = false;  // listen-only on the replay clock frames
  bool armed_ = false;      // listen-only: the StandUp request that arms the machine was issued
  ImuSample level_imu_;     // listen-only without an IMU: a level base at rest
  // The newest IMU reading that differed from the one before it, and when it came (frozen IMU
  // detection: a repeated reading is not a fresh one).
  ImuSample last_new_imu_;
  std::int64_t last_new_imu_ns_ = 0;
  bool have_imu_ = false;
};

// The I/O thread's body: DDS participant, command and IMU inputs, status and telemetry writers,
// the telemetry ring and transition log drained to spdlog, sd_notify WATCHDOG=1 while the
// control loop's heartbeat advances. Returns when shared.stopped.
// With a non-empty record_dir it also writes the telemetry CSVs (TelemetryRecorder).
// `security`: the participant's DDS Security (planSecurity of config.security, decided before the
// threads start so that a refusal stops the daemon at once).
void runIoThread(const DaemonConfig& config, const dynamics::Model& model, SharedState& shared,
                 TransitionLog& transitions, const dds::SecurityPlan& security = {},
                 const std::string& record_dir = {});

// Applies SCHED_FIFO priority, CPU affinity to the calling thread; returns what failed ("" when
// everything applied).
std::string applyThreadScheduling(const ThreadConfig& thread);

}  // namespace quadmpc::daemon
