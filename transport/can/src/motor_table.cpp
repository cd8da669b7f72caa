#include "quadmpc/can/motor_table.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

#include "quadmpc/can/motor_catalog.hpp"

namespace quadmpc::can {
namespace {

// Builds "<source>: motors[3] (FR_hip_joint): <what>" messages.
class Context {
 public:
  Context(std::string_view source, std::string where) : source_(source), where_(std::move(where)) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw MotorConfigError(fmt::format("{}: {}: {}", source_, where_, what));
  }
  void set_where(std::string where) { where_ = std::move(where); }

 private:
  std::string_view source_;
  std::string where_;
};

void reject_unknown_keys(const YAML::Node& map, std::initializer_list<std::string_view> known,
                         const Context& ctx) {
  for (const auto& kv : map) {
    // YAML allows a map or a list as a key, where as<std::string>() would throw.
    if (!kv.first.IsScalar()) ctx.fail("a key must be a name, not a YAML map or list");
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (std::string_view k : known) ok = ok || k == key;
    if (!ok) {
      std::string list;
      for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      ctx.fail(fmt::format("unknown key '{}' (known: {})", key, list));
    }
  }
}

template <typename T>
T required(const YAML::Node& map, const char* key, const Context& ctx) {
  const YAML::Node node = map[key];
  if (!node.IsDefined() || node.IsNull()) ctx.fail(fmt::format("missing '{}'", key));
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    ctx.fail(fmt::format("'{}' has the wrong type (line {})", key, node.Mark().line + 1));
  }
}

template <typename T>
T optional(const YAML::Node& map, const char* key, T fallback, const Context& ctx) {
  if (!map[key].IsDefined()) return fallback;
  return required<T>(map, key, ctx);
}

double positive(double v, const char* key, const Context& ctx) {
  if (!(v > 0.0) || !std::isfinite(v)) ctx.fail(fmt::format("'{}' must be > 0, got {}", key, v));
  return v;
}

std::uint32_t standard_id(const YAML::Node& map, const char* key, const Context& ctx) {
  const auto id = required<std::int64_t>(map, key, ctx);
  if (id < 1 || id > 0x7FF) ctx.fail(fmt::format("'{}' must be 0x001..0x7FF, got {}", key, id));
  return static_cast<std::uint32_t>(id);
}

// CubeMars IDs (AK Series Actuator Driver Manual V1.0.8, 5.3): commands go to the driver ID,
// replies come on "0X00 + Drive ID" with the driver ID in byte 0. So can_id is one byte, and
// master_id (the reply's CAN ID) may be 0x000.
std::uint32_t cubemars_id(const YAML::Node& map, const char* key, std::int64_t lo, std::int64_t hi,
                          const char* range, const char* why, const MotorConfig& m,
                          const Context& ctx) {
  const auto id = required<std::int64_t>(map, key, ctx);
  if (id < lo || id > hi) {
    ctx.fail(fmt::format("'{}' must be {} for the CubeMars model {} ({}), got {}", key, range,
                         m.model, why, id));
  }
  return static_cast<std::uint32_t>(id);
}

void cubemars_ids(const YAML::Node& map, MotorConfig& m, const Context& ctx) {
  m.can_id = cubemars_id(map, "can_id", 0x01, 0xFF, "0x01..0xFF",
                         "it is the driver ID, which the reply carries in its one byte D0", m, ctx);
  m.master_id =
      cubemars_id(map, "master_id", 0x000, 0x7FF, "0x000..0x7FF",
                  "the CAN ID its replies come on; 0x000 by the AK driver manual", m, ctx);
  if (m.master_id == m.can_id) {
    ctx.fail(fmt::format(
        "master_id must differ from can_id (0x{:02X}): a CubeMars reply on the command ID "
        "could not be told from a command in a log; the AK driver manual's drivers reply on "
        "0x000",
        m.can_id));
  }
}

MitRanges parse_ranges(const YAML::Node& node, MitRanges r, const Context& ctx) {
  if (!node.IsMap()) ctx.fail("'ranges' must be a map");
  reject_unknown_keys(node, {"position", "velocity", "torque", "kp", "kd"}, ctx);
  r.position = positive(optional(node, "position", r.position, ctx), "ranges.position", ctx);
  r.velocity = positive(optional(node, "velocity", r.velocity, ctx), "ranges.velocity", ctx);
  r.torque = positive(optional(node, "torque", r.torque, ctx), "ranges.torque", ctx);
  r.kp_max = positive(optional(node, "kp", r.kp_max, ctx), "ranges.kp", ctx);
  r.kd_max = positive(optional(node, "kd", r.kd_max, ctx), "ranges.kd", ctx);
  return r;
}

BusConfig parse_bus(const YAML::Node& node, Context& ctx) {
  if (!node.IsMap()) ctx.fail("each bus must be a map");
  reject_unknown_keys(node, {"name", "spec", "bitrate", "load_limit"}, ctx);
  BusConfig bus;
  bus.name = required<std::string>(node, "name", ctx);
  ctx.set_where(fmt::format("buses ({})", bus.name));
  bus.spec = required<std::string>(node, "spec", ctx);
  if (bus.spec.empty()) ctx.fail("'spec' is empty");
  const auto bitrate = optional<std::int64_t>(node, "bitrate", bus.bitrate, ctx);
  if (bitrate < 10'000 || bitrate > 1'000'000) {
    ctx.fail(fmt::format("'bitrate' must be 10000..1000000 bit/s, got {}", bitrate));
  }
  bus.bitrate = static_cast<std::uint32_t>(bitrate);
  bus.load_limit = optional(node, "load_limit", bus.load_limit, ctx);
  if (!(bus.load_limit > 0.0 && bus.load_limit <= 1.0)) {
    ctx.fail(fmt::format("'load_limit' must be in (0, 1], got {}", bus.load_limit));
  }
  return bus;
}

MotorConfig parse_motor(const YAML::Node& node, const MotorTable& table, Context& ctx) {
  if (!node.IsMap()) ctx.fail("each motor must be a map");
  reject_unknown_keys(node,
                      {"joint", "bus", "can_id", "master_id", "model", "ranges", "sign",
                       "zero_offset", "gear_ratio"},
                      ctx);
  MotorConfig m;
  m.joint = required<std::string>(node, "joint", ctx);
  ctx.set_where(fmt::format("motors ({})", m.joint));
  m.bus = required<std::string>(node, "bus", ctx);
  const int bus = table.find_bus(m.bus);
  if (bus < 0) ctx.fail(fmt::format("bus '{}' is not listed under buses:", m.bus));
  m.bus_index = static_cast<std::size_t>(bus);
  // The model first: it decides the protocol, and with it the rules for the IDs.
  m.model = required<std::string>(node, "model", ctx);
  const MotorSpec* spec = find_motor_spec(m.model);
  if (spec != nullptr) m.reply_format = spec->reply_format;
  if (m.reply_format == MitReplyFormat::kCubeMars) {
    cubemars_ids(node, m, ctx);
  } else {
    m.can_id = standard_id(node, "can_id", ctx);
    m.master_id = standard_id(node, "master_id", ctx);
    if (m.master_id == m.can_id) ctx.fail("master_id must differ from can_id");
  }
  const auto builtin = builtin_ranges(m.model);
  if (!builtin && !node["ranges"].IsDefined()) {
    ctx.fail(fmt::format("unknown model '{}' (built in: {}); give its 'ranges'", m.model,
                         motor_model_names()));
  }
  m.ranges = builtin.value_or(MitRanges{});
  if (node["ranges"].IsDefined()) {
    if (!builtin) {
      for (const char* key : {"position", "velocity", "torque", "kp", "kd"}) {
        if (!node["ranges"].IsMap() || !node["ranges"][key].IsDefined()) {
          ctx.fail(
              fmt::format("model '{}' is not built in, so ranges.{} is required", m.model, key));
        }
      }
    }
    m.ranges = parse_ranges(node["ranges"], m.ranges, ctx);
  }
  m.sign = optional(node, "sign", 1, ctx);
  if (m.sign != 1 && m.sign != -1) ctx.fail(fmt::format("'sign' must be 1 or -1, got {}", m.sign));
  m.zero_offset = optional(node, "zero_offset", 0.0, ctx);
  if (!std::isfinite(m.zero_offset)) ctx.fail("'zero_offset' must be finite");
  m.gear_ratio = positive(optional(node, "gear_ratio", 1.0, ctx), "gear_ratio", ctx);
  return m;
}

void check_unique(const MotorTable& table, std::string_view source) {
  for (std::size_t i = 0; i < table.motors.size(); ++i) {
    const MotorConfig& a = table.motors[i];
    for (std::size_t j = 0; j < i; ++j) {
      const MotorConfig& b = table.motors[j];
      auto fail = [&](const std::string& what) {
        throw MotorConfigError(fmt::format("{}: motors ({}): {}", source, a.joint, what));
      };
      if (a.joint == b.joint) fail("joint is listed twice");
      if (a.bus_index != b.bus_index) continue;
      const bool cubemars_a = a.reply_format == MitReplyFormat::kCubeMars;
      const bool cubemars_b = b.reply_format == MitReplyFormat::kCubeMars;
      if (cubemars_a && cubemars_b && a.can_id == b.can_id) {
        fail(fmt::format(
            "can_id 0x{:02X} on bus {} is already the CubeMars driver ID of {}: both drivers "
            "would take the same commands, and their replies (told apart by the driver ID in "
            "byte 0) could not be",
            a.can_id, a.bus, b.joint));
      }
      if (cubemars_a != cubemars_b && a.master_id == b.master_id) {
        const MotorConfig& cm = cubemars_a ? a : b;
        const MotorConfig& dm = cubemars_a ? b : a;
        fail(fmt::format(
            "master_id 0x{:03X} on bus {} is both the CubeMars reply ID of {} and the DaMiao "
            "feedback ID of {}; a bus may carry both kinds only with distinct feedback IDs",
            a.master_id, a.bus, cm.joint, dm.joint));
      }
      // On one bus every identifier must mean one thing, or frames would be misrouted. The one
      // exception: CubeMars motors may share their reply ID (replies carry the driver ID).
      const bool shared_reply = cubemars_a && cubemars_b && a.master_id == b.master_id;
      const std::uint32_t ids_a[] = {a.can_id, a.master_id};
      const std::uint32_t ids_b[] = {b.can_id, b.master_id};
      for (std::size_t ia = 0; ia < 2; ++ia) {
        for (std::size_t ib = 0; ib < 2; ++ib) {
          if (shared_reply && ia == 1 && ib == 1) continue;
          if (ids_a[ia] == ids_b[ib]) {
            fail(fmt::format("ID 0x{:03X} on bus {} is already used by {}", ids_a[ia], a.bus,
                             b.joint));
          }
        }
      }
      if (!cubemars_a && !cubemars_b && (a.can_id & 0xF) == (b.can_id & 0xF)) {
        // DaMiao feedback carries only the low nibble of the CAN ID.
        fail(fmt::format("can_id 0x{:03X} has the same low nibble as {} (0x{:03X}) on bus {}",
                         a.can_id, b.joint, b.can_id, a.bus));
      }
    }
  }
  for (std::size_t i = 0; i < table.buses.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (table.buses[i].name == table.buses[j].name) {
        throw MotorConfigError(
            fmt::format("{}: buses: '{}' is listed twice", source, table.buses[i].name));
      }
      if (table.buses[i].spec == table.buses[j].spec) {
        throw MotorConfigError(fmt::format("{}: buses: {} and {} have the same spec '{}'", source,
                                           table.buses[j].name, table.buses[i].name,
                                           table.buses[i].spec));
      }
    }
  }
}

}  // namespace

int MotorTable::find_by_master_id(std::size_t bus_index, std::uint32_t id) const noexcept {
  for (std::size_t i = 0; i < motors.size(); ++i) {
    if (motors[i].bus_index == bus_index && motors[i].master_id == id) return static_cast<int>(i);
  }
  return -1;
}

int MotorTable::find_reply(std::size_t bus_index, const CanFrame& frame) const noexcept {
  for (std::size_t i = 0; i < motors.size(); ++i) {
    if (motors[i].bus_index == bus_index && is_reply_of(motors[i], frame)) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

int MotorTable::find_joint(std::string_view joint) const noexcept {
  for (std::size_t i = 0; i < motors.size(); ++i) {
    if (motors[i].joint == joint) return static_cast<int>(i);
  }
  return -1;
}

int MotorTable::find_bus(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < buses.size(); ++i) {
    if (buses[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

MotorTable parse_motor_table(std::string_view yaml_text, std::string_view source) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::Exception& e) {
    throw MotorConfigError(fmt::format("{}: not valid YAML: {}", source, e.what()));
  }
  if (!root.IsMap()) throw MotorConfigError(fmt::format("{}: top level must be a map", source));
  MotorTable table;
  Context ctx(source, "buses");
  const YAML::Node buses = root["buses"];
  if (!buses.IsDefined() || !buses.IsSequence() || buses.size() == 0) {
    ctx.fail("a non-empty list 'buses:' is required");
  }
  for (std::size_t i = 0; i < buses.size(); ++i) {
    ctx.set_where(fmt::format("buses[{}]", i));
    table.buses.push_back(parse_bus(buses[i], ctx));
  }
  ctx.set_where("motors");
  const YAML::Node motors = root["motors"];
  if (!motors.IsDefined() || !motors.IsSequence() || motors.size() == 0) {
    ctx.fail("a non-empty list 'motors:' is required");
  }
  for (std::size_t i = 0; i < motors.size(); ++i) {
    ctx.set_where(fmt::format("motors[{}]", i));
    table.motors.push_back(parse_motor(motors[i], table, ctx));
  }
  check_unique(table, source);
  return table;
}

MotorTable load_motor_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw MotorConfigError("cannot read motor table '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return parse_motor_table(text.str(), path);
}

MitCommand joint_to_motor(const MotorConfig& m, const MitCommand& j) noexcept {
  const double s = m.sign, g = m.gear_ratio;
  return MitCommand{s * g * (j.position - m.zero_offset), s * g * j.velocity, j.kp / (g * g),
                    j.kd / (g * g), s * j.torque / g};
}

MitCommand motor_to_joint(const MotorConfig& m, const MitCommand& c) noexcept {
  const double s = m.sign, g = m.gear_ratio;
  return MitCommand{s * c.position / g + m.zero_offset, s * c.velocity / g, c.kp * g * g,
                    c.kd * g * g, s * g * c.torque};
}

MitFeedback motor_to_joint(const MotorConfig& m, const MitFeedback& f) noexcept {
  const double s = m.sign, g = m.gear_ratio;
  MitFeedback j = f;
  j.position = s * f.position / g + m.zero_offset;
  j.velocity = s * f.velocity / g;
  j.torque = s * g * f.torque;
  return j;
}

}  // namespace quadmpc::can
