#include "quadmpc/sim/sim_program.hpp"

#include <poll.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "quadmpc/dds/participant.hpp"
#include "quadmpc/sim/ground_truth_csv.hpp"
#include "quadmpc/sim/live_view.hpp"
#include "quadmpc/sim/offscreen_renderer.hpp"
#include "quadmpc/sim/scenario.hpp"
#include "quadmpc/sim/sim_dds.hpp"
#include "quadmpc/sim/simulation.hpp"

namespace quadmpc::sim {
namespace {

std::int64_t clock_ns(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  return ts;
}

// Until the absolute CLOCK_MONOTONIC deadline, answers frames as they arrive, so a controller's
// command is answered within microseconds rather than at the next physics step.
void serve_until(Simulation& sim, std::vector<pollfd>& fds, std::int64_t deadline_ns,
                 const std::atomic<bool>& stop) {
  for (;;) {
    const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
    if (now >= deadline_ns || stop.load()) return;
    const timespec wait = to_timespec(deadline_ns - now);
    for (pollfd& p : fds) p.revents = 0;
    const int ready = ppoll(fds.data(), fds.size(), &wait, nullptr);
    if (ready > 0) sim.serve_buses();
  }
}

// Writes the scenario's render events as PNG files into the output folder.
class PngFrames : public FrameSink {
 public:
  PngFrames(Simulation& sim, std::string directory, int max_width, int max_height)
      : sim_(sim),
        directory_(std::move(directory)),
        renderer_(sim.model(), max_width, max_height) {}
  void render(const std::string& file, const RenderView& view) override {
    write_png(directory_ + "/" + file,
              renderer_.render(sim_.mutable_data(), sim_.base_body(), view));
  }

 private:
  Simulation& sim_;
  std::string directory_;
  OffscreenRenderer renderer_;
};

}  // namespace

RunSummary run_simulator(const SimOptions& options, const std::atomic<bool>& stop) {
  if (options.priority > 0) {
    // Before any thread exists, so DDS's threads inherit it. The loop sleeps in ppoll between
    // steps, so a real-time priority does not starve anything; it keeps the robot's stand-in
    // on time on a loaded machine.
    sched_param p{};
    p.sched_priority = options.priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) {
      std::fprintf(stderr, "quadmpc-sim: SCHED_FIFO %d not applied: %s\n", options.priority,
                   std::strerror(errno));
    }
  }
  SimConfig config = load_sim_config(options.config_path);
  apply_bus_overrides(config, options.bus_overrides);
  config.robot.mesh_search_path.insert(config.robot.mesh_search_path.begin(),
                                       options.mesh_paths.begin(), options.mesh_paths.end());
  std::optional<ScenarioRunner> scenario;
  if (options.scenario_path) scenario.emplace(load_scenario(*options.scenario_path, config));

  Simulation sim(config, [](const std::string& warning) {
    std::fprintf(stderr, "quadmpc-sim: warning: %s\n", warning.c_str());
  });
  const dds::Participant participant(
      dds::ros_domain_id_from_environment(),
      dds::planSecurity(dds::securityFromCommandLine(options.keystore, options.enclave, "/robot")));
  ImuPublisher imu(participant, config.robot.imu_link);
  GroundTruthPublisher truth(participant, sim.base_link(), config.robot.feet);
  // Command writers only for a scenario: under DDS Security the robot's enclave may not publish
  // commands, and the simulator needs them only to replay a scenario's.
  std::optional<DdsCommandSink> commands;
  if (scenario) commands.emplace(participant);

  std::unique_ptr<GroundTruthCsv> csv;
  // The wall clock of simulated time: a row at the start and after each pause, so tools can map
  // the sim's stamps onto the daemon's CLOCK_MONOTONIC exactly (tools/demo-report).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> clock_csv(nullptr, &std::fclose);
  const std::int64_t epoch_realtime_ns = clock_ns(CLOCK_REALTIME);
  if (options.out_dir) {
    std::filesystem::create_directories(*options.out_dir);
    std::vector<std::string> joints;
    for (const can::MotorConfig& motor : config.motors.motors) joints.push_back(motor.joint);
    csv = std::make_unique<GroundTruthCsv>(*options.out_dir + "/ground_truth.csv",
                                           config.robot.feet, joints);
    sim.start_candump_logs(*options.out_dir, static_cast<double>(epoch_realtime_ns) * 1e-9);
    const std::string clock_path = *options.out_dir + "/sim_clock.csv";
    clock_csv.reset(std::fopen(clock_path.c_str(), "w"));
    if (!clock_csv) throw std::runtime_error("cannot write " + clock_path);
    std::fputs("t,monotonic_s\n", clock_csv.get());
  }
  const auto record_clock = [&](double t, std::int64_t monotonic_ns) {
    if (clock_csv)
      std::fprintf(clock_csv.get(), "%.6f,%.9f\n", t, static_cast<double>(monotonic_ns) * 1e-9);
  };

  std::unique_ptr<PngFrames> frames;
  if (scenario && scenario->has_render_events()) {
    if (!options.out_dir) throw std::runtime_error("the scenario's render events need --out DIR");
    int width = 1, height = 1;
    for (const ScenarioEvent& e : scenario->scenario().events) {
      if (e.kind != EventKind::kRender) continue;
      width = std::max(width, e.view.width);
      height = std::max(height, e.view.height);
    }
    try {
      frames = std::make_unique<PngFrames>(sim, *options.out_dir, width, height);
    } catch (const RenderError& e) {
      throw std::runtime_error(std::string("the scenario's render events cannot be served: ") +
                               e.what());
    }
  }

  // The window's thread polls the daemon's status for its caption; physics only offers states.
  std::optional<ControllerStatusListener> controller;
  std::unique_ptr<LiveView> view;
  if (options.view) {
    controller.emplace(participant);
    LiveViewOptions view_options;
    view_options.feet = config.robot.feet;
    view_options.controller = [&controller] { return controller->poll(); };
    try {
      view = std::make_unique<LiveView>(sim.model(), std::move(view_options));
    } catch (const ViewUnavailable& e) {
      std::fprintf(stderr, "quadmpc-sim: --view: %s; running headless\n", e.what());
    }
  }

  std::vector<pollfd> fds;
  for (std::size_t b = 0; b < sim.bus_count(); ++b)
    fds.push_back({sim.bus_native_handle(b), POLLIN, 0});

  std::optional<double> limit = options.duration_s;
  if (scenario && scenario->scenario().duration) {
    limit =
        limit ? std::min(*limit, *scenario->scenario().duration) : *scenario->scenario().duration;
  }

  const std::int64_t dt_ns = static_cast<std::int64_t>(std::llround(sim.timestep() * 1e9));
  const std::int64_t catch_up_ns = static_cast<std::int64_t>(options.max_catch_up_s * 1e9);
  const std::int64_t epoch_ns = clock_ns(CLOCK_MONOTONIC);
  std::int64_t start_ns = epoch_ns;  // wall time of simulated time 0 (moves after a stall)
  record_clock(0.0, epoch_ns);
  RunSummary summary;
  long long k = 0;
  while (!stop.load()) {
    if (limit && sim.time() + 1e-9 >= *limit) break;
    sim.serve_buses();
    if (scenario && !scenario->advance(sim, &*commands, frames.get())) break;
    const double t = sim.time();
    const StepOutputs out = sim.step();
    const std::int64_t stamp = epoch_ns + static_cast<std::int64_t>(std::llround(t * 1e9));
    if (out.imu) (void)imu.publish(stamp, sim.imu_reading(), config.simulator.imu);
    if (out.ground_truth) {
      (void)truth.publish(stamp, sim.ground_truth());
      if (csv) csv->write(sim.ground_truth());
    }
    if (view) view->offer(sim.data(), sim.ground_truth());
    ++k;
    if (!options.fast) {
      const std::int64_t deadline = start_ns + k * dt_ns;
      const std::int64_t now = clock_ns(CLOCK_MONOTONIC);
      if (now > deadline) {
        ++summary.late_steps;
        summary.max_lateness_s =
            std::max(summary.max_lateness_s, static_cast<double>(now - deadline) * 1e-9);
        // After a stall (a paused VM, a debugger) carry on from now instead of racing to
        // catch up, which would feed the controller a burst of fast-forwarded physics.
        if (now - deadline > catch_up_ns) {
          ++summary.pauses;
          summary.paused_s += static_cast<double>(now - deadline) * 1e-9;
          start_ns = now - k * dt_ns;
          record_clock(sim.time(), now);
        }
      } else {
        serve_until(sim, fds, deadline, stop);
      }
    }
  }
  summary.steps = k;
  for (std::size_t b = 0; b < sim.bus_count(); ++b)
    summary.buses.emplace_back(sim.bus_name(b), sim.bus_counters(b));
  summary.sim_time_s = sim.time();
  summary.wall_time_s = static_cast<double>(clock_ns(CLOCK_MONOTONIC) - epoch_ns) * 1e-9;
  if (csv) csv->flush();
  clock_csv.reset();
  sim.flush_logs();
  return summary;
}

}  // namespace quadmpc::sim
