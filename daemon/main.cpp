// quadmpcd: the control daemon. Parses the command line and the config, then runs the control,
// solver and I/O threads until SIGINT/SIGTERM (see daemon/README.md, "quadmpcd").
#include <signal.h>
#include <spdlog/async.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/mman.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "quadmpc/daemon/daemon_config.hpp"
#include "quadmpc/daemon/daemon_runtime.hpp"
#include "quadmpc/daemon/daemon_thread.hpp"
#include "quadmpc/daemon/mpc_planner.hpp"
#include "quadmpc/dynamics/urdf.hpp"

namespace {

constexpr const char* kUsage =
    "usage: quadmpcd --config FILE [--log-level L] [--check] [--bus NAME=SPEC]... [--set "
    "KEY=VALUE]...\n"
    "                [--record DIR] [--replay [--replay-clock wall|log]] [--help]\n"
    "\n"
    "  --config FILE     robot config (config/q12.yaml); every section is validated at start\n"
    "  --check           validate the config (URDF, motors, buses, limits) and exit:\n"
    "                    0 valid, 1 with every error printed\n"
    "  --log-level L     trace, debug, info (default), warn, error\n"
    "  --bus NAME=SPEC   put bus NAME on SPEC instead of the config's, e.g.\n"
    "                    --bus FL=udp://127.0.0.1:47001 (repeatable; as quadmpc-sim takes it)\n"
    "  --set KEY=VALUE   replace one value of the config, e.g. --set safety.motor_timeout_s=0.2\n"
    "                    (a simulator on a loaded machine answers late; repeatable)\n"
    "  --record DIR      write DIR/control.csv (every tick) and DIR/solves.csv (every solve)\n"
    "  --replay          listen only, for replayed logs: decode, estimate and step the safety\n"
    "                    machine, never send a frame, no MPC (daemon/README.md, \"Replay\")\n"
    "  --replay-clock C  wall (default): tick on this computer's clock as the log plays;\n"
    "                    log: tick on the log's time, from the replay clock frames that\n"
    "                    `quadmpc-canlog clock` writes into the log (any playback pace)\n"
    "\n"
    "Commands arrive over DDS (rt/quadmpc/gait_cmd, rt/cmd_vel, rt/quadmpc/estop; see\n"
    "quadmpc-ctl), status goes out on rt/quadmpc/status, rt/joint_states, rt/odom.\n"
    "`stand` stands the robot up under joint PD, then the MPC holds it; `locomote` walks it.\n"
    "SIGINT/SIGTERM damp, disable the motors, exit 0.\n"
    "Exit status: 0 clean stop or valid config, 1 error, 2 bad command line.\n";

volatile sig_atomic_t g_signal = 0;
void onSignal(int sig) {
  g_signal = sig;
}

}  // namespace

int main(int argc, char** argv) {
  // The solver's idle OpenMP team members must sleep, not spin: they run at the solver's
  // SCHED_FIFO priority, and a spinning one holds off the I/O thread on its CPU (the parallel
  // backward pass spins on its own barriers only while it works). libgomp reads
  // OMP_WAIT_POLICY once, when it is loaded, before main: setting it here would change
  // nothing (measured: an idle member spun through every 2 ms pause between regions). So the
  // daemon runs itself again with it set, unless the operator set it.
  if (std::getenv("OMP_WAIT_POLICY") == nullptr) {
    ::setenv("OMP_WAIT_POLICY", "passive", 1);
    ::execv("/proc/self/exe", argv);
    std::fprintf(stderr,
                 "quadmpcd: cannot run itself again with OMP_WAIT_POLICY=passive (%s): "
                 "idle solver threads may spin\n",
                 std::strerror(errno));
  }
  std::string config_path, log_level = "info";
  bool check = false, replay = false, log_clock = false;
  std::string replay_clock;
  std::vector<std::string> bus_overrides, settings;
  std::string record_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "quadmpcd: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--config") {
      config_path = value();
    } else if (a == "--log-level") {
      log_level = value();
    } else if (a == "--check") {
      check = true;
    } else if (a == "--bus") {
      bus_overrides.push_back(value());
    } else if (a == "--set") {
      settings.push_back(value());
    } else if (a == "--record") {
      record_dir = value();
    } else if (a == "--replay") {
      replay = true;
    } else if (a == "--replay-clock") {
      replay_clock = value();
      if (replay_clock != "wall" && replay_clock != "log") {
        std::fprintf(stderr, "quadmpcd: --replay-clock is wall or log, not '%s'\n",
                     replay_clock.c_str());
        return 2;
      }
      log_clock = replay_clock == "log";
    } else {
      std::fprintf(stderr, "quadmpcd: unknown option '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (config_path.empty()) {
    std::fprintf(stderr, "quadmpcd: --config FILE is required\n%s", kUsage);
    return 2;
  }
  if (!replay_clock.empty() && !replay) {
    std::fprintf(stderr, "quadmpcd: --replay-clock is for --replay only\n");
    return 2;
  }
  const auto level = spdlog::level::from_str(log_level);
  if (level == spdlog::level::off && log_level != "off") {
    std::fprintf(stderr, "quadmpcd: unknown log level '%s'\n", log_level.c_str());
    return 2;
  }

  quadmpc::daemon::DaemonConfig config;
  try {
    config = quadmpc::daemon::loadDaemonConfig(config_path, bus_overrides, settings);
  } catch (const quadmpc::daemon::DaemonConfigError& e) {
    std::fprintf(stderr, "quadmpcd: %zu error(s) in the config:\n%s", e.errors().size(), e.what());
    return 1;
  }
  if (check) {
    // The MPC problem is built too: it checks the solver section against the robot.
    try {
      const auto model = std::make_shared<const quadmpc::dynamics::Model>(
          quadmpc::daemon::buildRobotModel(config));
      quadmpc::daemon::MpcPlanner planner(model, config);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "quadmpcd: %s: solver: %s\n", config_path.c_str(), e.what());
      return 1;
    }
    // The enclave too: a robot that would refuse to start must not pass the check.
    if (config.security.enable) {
      const auto problems = quadmpc::dds::checkEnclave(config.security, std::time(nullptr));
      for (const auto& p : problems) std::fprintf(stderr, "quadmpcd: %s\n", p.c_str());
      if (!problems.empty()) return 1;
    }
    std::printf("%s: valid (%zu buses, %zu motors, MPC %d knots x %g s%s)\n", config_path.c_str(),
                config.motors.buses.size(), config.motors.motors.size(), config.solver.knots,
                config.solver.dt,
                config.security.enable
                    ? (", DDS Security enclave " + config.security.enclave).c_str()
                    : ", DDS Security off");
    return 0;
  }

  // Fail closed before anything starts: security asked for and unusable stops the daemon here.
  quadmpc::dds::SecurityPlan security;
  try {
    security = quadmpc::dds::planSecurity(config.security);
  } catch (const quadmpc::dds::SecurityError& e) {
    for (const auto& reason : e.reasons()) std::fprintf(stderr, "quadmpcd: %s\n", reason.c_str());
    std::fprintf(stderr, "quadmpcd: refusing to start with DDS Security not usable (%s)\n",
                 config.security.source.c_str());
    return 1;
  }

  // Before any thread starts: the libraries' threads (spdlog's, Cyclone DDS's) get a stack of
  // the configured size instead of glibc's 8 MB, all of it resident under mlockall.
  try {
    quadmpc::daemon::setDefaultThreadStack(config.threads.library_stack_kb);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpcd: %s\n", e.what());
    return 1;
  }
  // Asynchronous logging: the threads that log never wait for the terminal.
  spdlog::init_thread_pool(8192, 1);
  auto logger = std::make_shared<spdlog::async_logger>(
      "quadmpcd", std::make_shared<spdlog::sinks::stderr_color_sink_mt>(), spdlog::thread_pool(),
      spdlog::async_overflow_policy::overrun_oldest);
  spdlog::set_default_logger(logger);
  spdlog::set_level(level);
  spdlog::flush_every(std::chrono::seconds(1));

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  try {
    const auto model_ptr =
        std::make_shared<const quadmpc::dynamics::Model>(quadmpc::daemon::buildRobotModel(config));
    const quadmpc::dynamics::Model& model = *model_ptr;
    auto shared = std::make_unique<quadmpc::daemon::SharedState>();
    auto loop_ptr = log_clock
                        ? std::make_unique<quadmpc::daemon::ControlLoop>(
                              config, model, *shared, quadmpc::daemon::ControlLoop::OnLogClock{})
                        : std::make_unique<quadmpc::daemon::ControlLoop>(config, model, *shared);
    quadmpc::daemon::ControlLoop& loop = *loop_ptr;
    if (replay && !log_clock) loop.setListenOnly(true);
    if (replay)
      spdlog::info(
          "replay: listen-only, no MPC; the safety machine arms itself; ticking on {}",
          log_clock ? "the log's time (its replay clock frames)" : "this computer's clock");
    spdlog::info(
        "quadmpcd: {} on {} buses ({}), control at {} Hz", config_path, loop.busCount(),
        [&] {
          std::string s;
          for (const auto& b : config.motors.buses) s += b.name + "=" + b.spec + " ";
          return s;
        }(),
        config.control.rate_hz);
    if (config.threads.lock_memory) {
      if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
        spdlog::warn("mlockall failed ({}): memory is not locked, page faults may delay ticks",
                     std::strerror(errno));
      } else {
        spdlog::info("memory locked (mlockall)");
      }
    }

    std::atomic<bool> io_failed{false};
    using quadmpc::daemon::DaemonThread;
    DaemonThread io("qmpc-io", config.threads.io.stack_kb, [&] {
      if (const auto failed = quadmpc::daemon::applyThreadScheduling(config.threads.io);
          !failed.empty())
        spdlog::warn("I/O thread scheduling not applied: {}", failed);
      try {
        quadmpc::daemon::runIoThread(config, model, *shared, loop.transitions(), security,
                                     record_dir);
      } catch (const std::exception& e) {
        spdlog::error("I/O thread: {}", e.what());
        io_failed.store(true);
        shared->io_ready.store(true);
        shared->stop.store(true);
      }
    });
    while (!shared->io_ready.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));

    DaemonThread solver;
    if (!replay)
      solver = DaemonThread("qmpc-solver", config.threads.solver.stack_kb, [&] {
        if (const auto failed = quadmpc::daemon::applyThreadScheduling(config.threads.solver);
            !failed.empty())
          spdlog::warn("solver thread scheduling not applied: {}", failed);
        // The OpenMP team starts at the solver's first parallel region, from this thread, and
        // runs the solver's code: it gets the solver's stack (unless OMP_STACKSIZE says).
        try {
          quadmpc::daemon::setDefaultThreadStack(config.threads.solver.stack_kb);
        } catch (const std::exception& e) {
          spdlog::warn("the OpenMP team keeps the libraries' stack size: {}", e.what());
        }
        quadmpc::daemon::runSolverThread(config, model_ptr, *shared);
      });
    DaemonThread control("qmpc-control", config.threads.control.stack_kb, [&] {
      const auto failed = quadmpc::daemon::applyThreadScheduling(config.threads.control);
      if (!failed.empty()) {
        spdlog::warn("control thread runs without real-time scheduling: {}", failed);
      } else {
        spdlog::info("control thread: priority {} (SCHED_FIFO when > 0), CPU {}",
                     config.threads.control.priority, config.threads.control.cpu);
      }
      loop.run();
    });
    if (!shared->stop.load()) {
      sd_notify(0, "READY=1");
      spdlog::info("ready");
    }
    while (g_signal == 0 && !shared->stop.load())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (g_signal != 0) {
      spdlog::info("{}: damping, then disabling the motors", strsignal(g_signal));
      sd_notify(0, "STOPPING=1");
    }
    shared->stop.store(true);
    control.join();
    if (solver.joinable()) solver.join();
    spdlog::info("motors disabled");
    io.join();
    if (const auto dropped = spdlog::thread_pool()->overrun_counter(); dropped > 0)
      spdlog::warn("log: {} messages dropped while its queue was full", dropped);
    spdlog::info("stopped");
    spdlog::shutdown();
    return io_failed.load() ? 1 : 0;
  } catch (const std::exception& e) {
    spdlog::error("quadmpcd: {}", e.what());
    spdlog::shutdown();
    return 1;
  }
}
