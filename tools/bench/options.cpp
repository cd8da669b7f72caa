#include "options.hpp"

#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace quadmpc::bench {
namespace {

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) parts.push_back(item);
  return parts;
}

double toDouble(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw std::invalid_argument(flag + ": not a number: " + text);
  return value;
}

int toPositiveInt(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || value < 1 || value > 1000000) {
    throw std::invalid_argument(flag + ": expected a positive integer, got " + text);
  }
  return static_cast<int>(value);
}

}  // namespace

const char* usage() {
  return "usage: quadmpc-bench [gait|crocoddyl-walk] --urdf FILE [--feet LF,RF,LH,RH]\n"
         "                     [--gait walk|trot] [--knots-per-step N] [--dt S] [--threads N]\n"
         "                     [--iters N] [--repeats N] [--vx M/S] [--posture HIP,THIGH,CALF]\n"
         "                     [--dense-transitions] [--method fddp|box-fddp|proxddp]\n"
         "                     [--constrained] [--parallel-riccati off|on|auto]\n"
         "       quadmpc-bench lq [--nx N] [--nu N] [--nc N] [--knots N] [--threads N]\n"
         "                     [--repeats N] [--seed N] [--method fddp|proxddp]\n"
         "                     [--parallel-riccati off|on|auto]\n"
         "       quadmpc-bench exchange [--repeats N]\n"
         "Prints per-iteration, calc, calcDiff, backward and forward times (median, p90) as "
         "JSON; lq: one backward and forward pass of the constrained LQ (backward_ms, "
         "forward_ms, total_ms); exchange: the median time two cores take to swap halves of a "
         "36 x 36 matrix (exchange_us), what the parallel backward pass pays per knot.\n";
}

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + ": missing value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      o.help = true;
    } else if (arg == "crocoddyl-walk" || arg == "gait" || arg == "lq" || arg == "exchange") {
      o.mode = arg;
    } else if (arg == "--method") {
      o.method = value();
      if (o.method != "fddp" && o.method != "box-fddp" && o.method != "proxddp") {
        throw std::invalid_argument("--method: expected fddp, box-fddp or proxddp, got " +
                                    o.method);
      }
    } else if (arg == "--constrained") {
      o.constrained = true;
    } else if (arg == "--nx") {
      o.nx = toPositiveInt(arg, value());
    } else if (arg == "--nu") {
      o.nu = toPositiveInt(arg, value());
    } else if (arg == "--nc") {
      const std::string text = value();
      o.nc = text == "0" ? 0 : toPositiveInt(arg, text);
    } else if (arg == "--knots") {
      o.knots = toPositiveInt(arg, value());
    } else if (arg == "--seed") {
      o.seed = static_cast<unsigned>(toPositiveInt(arg, value()));
    } else if (arg == "--urdf") {
      o.urdf = value();
    } else if (arg == "--feet") {
      const auto parts = splitCommas(value());
      if (parts.size() != 4) throw std::invalid_argument("--feet: expected four frame names");
      for (int f = 0; f < 4; ++f) o.feet[f] = parts[f];
    } else if (arg == "--gait") {
      o.gait = value();
      if (o.gait != "walk" && o.gait != "trot") {
        throw std::invalid_argument("--gait: expected walk or trot, got " + o.gait);
      }
    } else if (arg == "--posture") {
      const auto parts = splitCommas(value());
      if (parts.size() != 3) throw std::invalid_argument("--posture: expected hip,thigh,calf");
      for (int j = 0; j < 3; ++j) o.leg_posture[j] = toDouble(arg, parts[j]);
    } else if (arg == "--knots-per-step") {
      o.knots_per_step = toPositiveInt(arg, value());
    } else if (arg == "--dt") {
      o.dt = toDouble(arg, value());
      if (!(o.dt > 0.0)) throw std::invalid_argument("--dt: must be > 0");
    } else if (arg == "--parallel-riccati") {
      o.parallel_riccati = value();
      if (o.parallel_riccati != "off" && o.parallel_riccati != "on" &&
          o.parallel_riccati != "auto") {
        throw std::invalid_argument("--parallel-riccati: expected off, on or auto, got " +
                                    o.parallel_riccati);
      }
    } else if (arg == "--threads") {
      o.threads = toPositiveInt(arg, value());
    } else if (arg == "--iters") {
      o.iters = toPositiveInt(arg, value());
    } else if (arg == "--repeats") {
      o.repeats = toPositiveInt(arg, value());
    } else if (arg == "--vx") {
      o.vx = toDouble(arg, value());
    } else if (arg == "--dense-transitions") {
      o.dense_transitions = true;
    } else {
      throw std::invalid_argument("unknown argument: " + arg);
    }
  }
  if (!o.help && o.mode != "lq" && o.mode != "exchange" && o.urdf.empty()) {
    throw std::invalid_argument("--urdf FILE is required");
  }
  return o;
}

}  // namespace quadmpc::bench
