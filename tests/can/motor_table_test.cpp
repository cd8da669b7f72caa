// The motor table's YAML schema (config/q12.yaml, config/examples/motors-commented.yaml), its
// error messages, the joint <-> motor conversions, and the bus-load check's arithmetic.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "motor_table_error.hpp"
#include "quadmpc/can/bus_load.hpp"
#include "quadmpc/can/motor_table.hpp"
#include "test_paths.hpp"

namespace quadmpc::can {
namespace {

constexpr const char* kOneMotor = R"(
buses:
  - {name: A, spec: vcan0}
motors:
  - {joint: j0, bus: A, can_id: 0x01, master_id: 0x11, model: DM-J4310}
)";

std::string error_of(const std::string& yaml) {
  return test::motor_table_error(yaml);
}

TEST(MotorTable, Q12HasTwelveDm8009MotorsOnFourBuses) {
  const MotorTable t = load_motor_table(quadmpc::test::source_path("config/q12.yaml"));
  ASSERT_EQ(t.buses.size(), 4u);
  ASSERT_EQ(t.motors.size(), 12u);
  const char* legs[] = {"FL", "FR", "RL", "RR"};
  const char* parts[] = {"hip", "thigh", "calf"};
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(t.buses[leg].name, legs[leg]);
    EXPECT_EQ(t.buses[leg].spec, "can" + std::to_string(leg));
    EXPECT_EQ(t.buses[leg].bitrate, 1'000'000u);
    for (int p = 0; p < 3; ++p) {
      const int i = t.find_joint(std::string(legs[leg]) + "_" + parts[p] + "_joint");
      ASSERT_GE(i, 0);
      const MotorConfig& m = t.motors[i];
      EXPECT_EQ(m.bus_index, static_cast<std::size_t>(leg));
      EXPECT_EQ(m.can_id, static_cast<std::uint32_t>(p + 1));
      EXPECT_EQ(m.master_id, m.can_id + 0x10);
      EXPECT_EQ(m.model, "DM-J8009");
      EXPECT_EQ(m.ranges.torque, 54.0);
      EXPECT_EQ(t.find_by_master_id(leg, m.master_id), i);
    }
  }
  EXPECT_EQ(t.find_by_master_id(0, 0x14), -1);
  // The q12 buses pass the load check at 1 kHz (81 % against their 85 % limit).
  EXPECT_NO_THROW(check_bus_load(t, 1000.0));
}

TEST(MotorTable, CommentedExampleParsesWithEveryKey) {
  const MotorTable t =
      load_motor_table(quadmpc::test::source_path("config/examples/motors-commented.yaml"));
  ASSERT_EQ(t.motors.size(), 1u);
  EXPECT_EQ(t.buses[0].load_limit, 0.80);
  EXPECT_EQ(t.motors[0].ranges.velocity, 45.0);
  EXPECT_EQ(t.motors[0].sign, 1);
}

TEST(MotorTable, DefaultsAndRangeOverrides) {
  MotorTable t = parse_motor_table(kOneMotor);
  EXPECT_EQ(t.buses[0].bitrate, 1'000'000u);
  EXPECT_EQ(t.buses[0].load_limit, 0.80);
  EXPECT_EQ(t.motors[0].ranges.velocity, 30.0);
  EXPECT_EQ(t.motors[0].sign, 1);
  EXPECT_EQ(t.motors[0].gear_ratio, 1.0);
  t = parse_motor_table(R"(
buses: [{name: A, spec: vcan0}]
motors:
  - {joint: j0, bus: A, can_id: 1, master_id: 17, model: DM-J4310, ranges: {torque: 12},
     sign: -1, zero_offset: 0.5, gear_ratio: 2}
  - {joint: j1, bus: A, can_id: 2, master_id: 18, model: custom,
     ranges: {position: 3.14, velocity: 20, torque: 7, kp: 100, kd: 2}}
)");
  EXPECT_EQ(t.motors[0].ranges.torque, 12.0);
  EXPECT_EQ(t.motors[0].ranges.velocity, 30.0);
  EXPECT_EQ(t.motors[0].sign, -1);
  EXPECT_EQ(t.motors[1].ranges.kp_max, 100.0);
  EXPECT_EQ(t.motors[1].ranges.position, 3.14);
}

TEST(MotorTable, ErrorsNameTheFileTheMotorAndTheProblem) {
  struct Case {
    std::string yaml;
    std::string expected;
  };
  const std::string bus = "buses: [{name: A, spec: vcan0}]\n";
  const std::vector<Case> cases{
      {"motors: []", "buses"},
      {bus + "motors: []", "'motors:' is required"},
      {bus + "motors: [{joint: j, bus: B, can_id: 1, master_id: 17, model: DM-J4310}]",
       "motors (j): bus 'B' is not listed"},
      {bus + "motors: [{joint: j, bus: A, can_id: 0x800, master_id: 17, model: DM-J4310}]",
       "motors (j): 'can_id' must be 0x001..0x7FF"},
      {bus + "motors: [{joint: j, bus: A, can_id: 1, master_id: 1, model: DM-J4310}]",
       "master_id must differ"},
      {bus + "motors: [{joint: j, bus: A, can_id: 1, master_id: 17, model: DM-X}]",
       "unknown model 'DM-X'"},
      {bus + "motors: [{joint: j, bus: A, can_id: 1, master_id: 17, model: X, ranges: {kp: 1}}]",
       "ranges.position is required"},
      {bus + "motors: [{joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310, sign: 2}]",
       "'sign' must be 1 or -1"},
      {bus + "motors: [{joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310, "
             "gear_ratio: 0}]",
       "'gear_ratio' must be > 0"},
      {bus + "motors: [{joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310, cna_id: 3}]",
       "unknown key 'cna_id'"},
      {bus + "motors: [{joint: j, bus: A, can_id: one, master_id: 17, model: DM-J4310}]",
       "'can_id' has the wrong type"},
      {bus + "motors:\n  - {joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310}\n"
             "  - {joint: k, bus: A, can_id: 17, master_id: 33, model: DM-J4310}",
       "motors (k): ID 0x011 on bus A is already used by j"},
      {bus + "motors:\n  - {joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310}\n"
             "  - {joint: k, bus: A, can_id: 0x21, master_id: 0x31, model: DM-J4310}",
       "same low nibble"},
      {bus + "motors:\n  - {joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310}\n"
             "  - {joint: j, bus: A, can_id: 2, master_id: 18, model: DM-J4310}",
       "joint is listed twice"},
      {"buses: [{name: A, spec: vcan0, bitrate: 5}]\nmotors: []", "'bitrate' must be"},
      {"buses: [{name: A, spec: a}, {name: A, spec: b}]\n"
       "motors: [{joint: j, bus: A, can_id: 1, master_id: 17, model: DM-J4310}]",
       "'A' is listed twice"},
      {"buses: [unclosed", "not valid YAML"},
      // A YAML list as a key: it escaped as YAML::BadConversion (found by fuzz_daemon_config).
      {bus + "motors:\n  - joint: j\n    bus: A\n    can_id: 1\n    master_id: 17\n"
             "    model: DM-J4310\n    ? [x]\n    : 3",
       "a key must be a name"},
  };
  for (const Case& c : cases) {
    const std::string what = error_of(c.yaml);
    EXPECT_NE(what.find("test.yaml"), std::string::npos) << c.yaml << "\n-> " << what;
    EXPECT_NE(what.find(c.expected), std::string::npos) << c.yaml << "\n-> " << what;
  }
  EXPECT_THROW(load_motor_table("/nonexistent/robot.yaml"), MotorConfigError);
}

TEST(MotorTable, SameIdsOnDifferentBusesAreFine) {
  EXPECT_NO_THROW(parse_motor_table(R"(
buses: [{name: A, spec: vcan0}, {name: B, spec: vcan1}]
motors:
  - {joint: a, bus: A, can_id: 1, master_id: 17, model: DM-J4310}
  - {joint: b, bus: B, can_id: 1, master_id: 17, model: DM-J4310}
)"));
}

TEST(MotorTable, JointMotorConversionsByHand) {
  MotorConfig m;
  m.sign = -1;
  m.gear_ratio = 2.0;
  m.zero_offset = 0.3;
  // q_motor = sign * gear * (q - offset) = -1 * 2 * (1.3 - 0.3) = -2; dq_motor = -2 * 0.5 = -1;
  // tau_motor = sign * tau / gear = -4 / 2 = -2; kp, kd scale by 1/4.
  const MitCommand motor = joint_to_motor(m, MitCommand{1.3, 0.5, 40.0, 2.0, 4.0});
  EXPECT_DOUBLE_EQ(motor.position, -2.0);
  EXPECT_DOUBLE_EQ(motor.velocity, -1.0);
  EXPECT_DOUBLE_EQ(motor.kp, 10.0);
  EXPECT_DOUBLE_EQ(motor.kd, 0.5);
  EXPECT_DOUBLE_EQ(motor.torque, -2.0);
  const MitCommand back = motor_to_joint(m, motor);
  EXPECT_DOUBLE_EQ(back.position, 1.3);
  EXPECT_DOUBLE_EQ(back.kp, 40.0);
  EXPECT_DOUBLE_EQ(back.torque, 4.0);
  MitFeedback fb;
  fb.position = -2.0;
  fb.velocity = 4.0;
  fb.torque = 1.5;
  const MitFeedback joint = motor_to_joint(m, fb);
  EXPECT_DOUBLE_EQ(joint.position, 1.3);
  EXPECT_DOUBLE_EQ(joint.velocity, -2.0);
  EXPECT_DOUBLE_EQ(joint.torque, -3.0);
  // The same stiffness at the joint: a joint error e gives kp_joint * e of joint torque.
  const double e = 0.01;
  const MitCommand at_error = joint_to_motor(m, MitCommand{0.3 + e, 0, 40.0, 0, 0});
  const double motor_torque = at_error.kp * (at_error.position - 0.0);
  EXPECT_NEAR(std::abs(m.sign * m.gear_ratio * motor_torque), 40.0 * e, 1e-12);
}

TEST(MotorTable, LookupsAndConversionsDoNotAllocate) {
  const MotorTable t = load_motor_table(quadmpc::test::source_path("config/q12.yaml"));
  quadmpc::test::AllocationScope scope;
  int found = 0;
  for (std::uint32_t id = 0x11; id <= 0x13; ++id) found += t.find_by_master_id(2, id) >= 0;
  const MitCommand c = joint_to_motor(t.motors[4], MitCommand{0.1, 0.2, 30, 1, 2});
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(found, 3);
  EXPECT_DOUBLE_EQ(c.position, 0.1);
}

// CubeMars (AK) motors: master_id is the CAN ID the replies come on (0x000 by the AK driver
// manual), shared by the bus's AK drivers, which the reply tells apart by byte 0 = can_id.
TEST(MotorTableCubeMars, SharedReplyIdIsRoutedByDriverId) {
  const MotorTable t = parse_motor_table(R"(
buses: [{name: A, spec: vcan0}, {name: B, spec: vcan1}]
motors:
  - {joint: a1, bus: A, can_id: 0x01, master_id: 0x000, model: AK80-9}
  - {joint: a2, bus: A, can_id: 0x11, master_id: 0x000, model: AK80-9}
  - {joint: a3, bus: A, can_id: 0xFF, master_id: 0x000, model: AK80-9}
  - {joint: b1, bus: B, can_id: 0x01, master_id: 0x000, model: AK10-9}
)");
  // 0x01 and 0x11 share a low nibble: that DaMiao rule does not apply (the whole byte is sent).
  ASSERT_EQ(t.motors.size(), 4u);
  EXPECT_EQ(t.motors[2].master_id, 0x000u);
  EXPECT_EQ(t.motors[2].reply_format, MitReplyFormat::kCubeMars);
  auto reply = [](std::uint8_t driver) {
    return make_classic_frame(0x000,
                              std::array<std::uint8_t, 8>{driver, 0x80, 0, 0x80, 8, 0, 30, 0});
  };
  EXPECT_EQ(t.find_reply(0, reply(0x01)), 0);
  EXPECT_EQ(t.find_reply(0, reply(0x11)), 1);
  EXPECT_EQ(t.find_reply(0, reply(0xFF)), 2);
  EXPECT_EQ(t.find_reply(1, reply(0x01)), 3);
  EXPECT_EQ(t.find_reply(0, reply(0x02)), -1);
  EXPECT_EQ(t.find_reply(1, reply(0x11)), -1);
  CanFrame other_id = reply(0x01);
  other_id.id = 0x001;
  EXPECT_EQ(t.find_reply(0, other_id), -1);
  EXPECT_EQ(t.find_by_master_id(0, 0x000), 0);  // the first of the sharers
  // DaMiao routing is unchanged: by the CAN ID alone.
  const MotorTable q12 = load_motor_table(quadmpc::test::source_path("config/q12.yaml"));
  EXPECT_EQ(q12.find_reply(0, make_classic_frame(0x12, std::array<std::uint8_t, 8>{0x12})),
            q12.find_by_master_id(0, 0x12));
}

TEST(MotorTableCubeMars, ErrorsNameTheMotorAndTheKey) {
  struct Case {
    std::string yaml;
    std::vector<std::string> expected;
  };
  const std::string bus = "buses: [{name: A, spec: vcan0}, {name: B, spec: vcan1}]\nmotors:\n";
  const std::vector<Case> cases{
      // Two AK drivers with one driver ID on a bus.
      {bus + "  - {joint: j, bus: A, can_id: 2, master_id: 0, model: AK80-9}\n"
             "  - {joint: k, bus: A, can_id: 2, master_id: 0, model: AK80-9}",
       {"motors (k)", "can_id 0x02 on bus A is already the CubeMars driver ID of j"}},
      // The driver ID is one byte (the reply's byte 0).
      {bus + "  - {joint: j, bus: A, can_id: 0x100, master_id: 0, model: AK80-9}",
       {"motors (j)", "'can_id' must be 0x01..0xFF for the CubeMars model AK80-9", "got 256"}},
      {bus + "  - {joint: j, bus: A, can_id: 0, master_id: 0x10, model: AK70-10}",
       {"motors (j)", "'can_id' must be 0x01..0xFF"}},
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: 0x800, model: AK80-9}",
       {"motors (j)", "'master_id' must be 0x000..0x7FF", "0x000 by the AK driver manual"}},
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: -1, model: AK80-9}",
       {"motors (j)", "'master_id' must be 0x000..0x7FF"}},
      {bus + "  - {joint: j, bus: A, can_id: 5, master_id: 5, model: AK60-6}",
       {"motors (j)", "master_id must differ from can_id (0x05)"}},
      // A mixed bus needs distinct feedback IDs.
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: 0x13, model: AK80-9}\n"
             "  - {joint: k, bus: A, can_id: 3, master_id: 0x13, model: DM-J8009}",
       {"motors (k)",
        "master_id 0x013 on bus A is both the CubeMars reply ID of j and the "
        "DaMiao feedback ID of k"}},
      // The reply ID may not be another motor's command ID.
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: 0x02, model: AK80-9}\n"
             "  - {joint: k, bus: A, can_id: 2, master_id: 0x12, model: DM-J8009}",
       {"motors (k)", "ID 0x002 on bus A is already used by j"}},
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: 0, model: AK80-9}\n"
             "  - {joint: k, bus: A, can_id: 2, master_id: 1, model: AK80-9}",
       {"motors (k)", "ID 0x001 on bus A is already used by j"}},
      // DaMiao keeps its rules: no 0x000, unique IDs, unique low nibbles.
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: 0, model: DM-J8009}",
       {"motors (j)", "'master_id' must be 0x001..0x7FF"}},
      {bus + "  - {joint: j, bus: A, can_id: 1, master_id: 0x11, model: DM-J8009}\n"
             "  - {joint: k, bus: A, can_id: 2, master_id: 0x11, model: DM-J8009}",
       {"motors (k)", "ID 0x011 on bus A is already used by j"}},
  };
  for (const Case& c : cases) {
    const std::string what = error_of(c.yaml);
    EXPECT_NE(what.find("test.yaml"), std::string::npos) << c.yaml << "\n-> " << what;
    for (const std::string& e : c.expected) {
      EXPECT_NE(what.find(e), std::string::npos) << c.yaml << "\n-> " << what << "\nmissing: " << e;
    }
  }
  // Fine: the same driver IDs on different buses, and a mixed bus with distinct IDs.
  EXPECT_EQ(error_of(bus + "  - {joint: j, bus: A, can_id: 2, master_id: 0, model: AK80-9}\n"
                           "  - {joint: k, bus: B, can_id: 2, master_id: 0, model: AK80-9}\n"
                           "  - {joint: l, bus: A, can_id: 3, master_id: 0x13, model: DM-J8009}"),
            "");
}

TEST(MotorTableCubeMars, FindReplyDoesNotAllocate) {
  const MotorTable t = parse_motor_table(R"(
buses: [{name: A, spec: vcan0}]
motors:
  - {joint: a1, bus: A, can_id: 1, master_id: 0, model: AK80-9}
  - {joint: a2, bus: A, can_id: 2, master_id: 0, model: AK80-9}
)");
  const CanFrame f = make_classic_frame(0x000, std::array<std::uint8_t, 8>{0x02});
  quadmpc::test::AllocationScope scope;
  const int found = t.find_reply(0, f);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(found, 1);
}

TEST(BusLoad, WorstCaseFrameBitsMatchTheFormula) {
  // 8 bytes, standard ID: 64 data + 47 overhead + floor(97 / 4) = 24 stuff bits.
  EXPECT_EQ(worst_case_frame_bits(8), 135);
  EXPECT_EQ(worst_case_frame_bits(0), 55);         // 47 + floor(33 / 4) = 8
  EXPECT_EQ(worst_case_frame_bits(8, true), 160);  // 64 + 67 + floor(117 / 4) = 29
}

TEST(BusLoad, RefusesOverTheLimitNamingBusAndNumbers) {
  MotorTable t = parse_motor_table(R"(
buses: [{name: FL, spec: can0}, {name: FR, spec: can1, bitrate: 500000}]
motors:
  - {joint: a, bus: FL, can_id: 1, master_id: 17, model: DM-J8009}
  - {joint: b, bus: FL, can_id: 2, master_id: 18, model: DM-J8009}
  - {joint: c, bus: FL, can_id: 3, master_id: 19, model: DM-J8009}
  - {joint: d, bus: FR, can_id: 1, master_id: 17, model: DM-J8009}
)");
  const auto loads = compute_bus_load(t, 1000.0);
  ASSERT_EQ(loads.size(), 2u);
  // FL: 3 * 2 * 135 * 1000 = 810000 bit/s of 1 Mbit/s; FR: 270000 of 500000.
  EXPECT_DOUBLE_EQ(loads[0].bits_per_second, 810000.0);
  EXPECT_DOUBLE_EQ(loads[0].load, 0.81);
  EXPECT_DOUBLE_EQ(loads[1].load, 0.54);
  try {
    check_bus_load(t, 1000.0);
    FAIL() << "81 % passed an 80 % limit";
  } catch (const BusLoadError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bus FL (can0)"), std::string::npos) << what;
    EXPECT_NE(what.find("81.0 %"), std::string::npos) << what;
    EXPECT_NE(what.find("810000 bit/s"), std::string::npos) << what;
    EXPECT_EQ(what.find("FR"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(check_bus_load(t, 900.0));  // 72.9 %
  t.buses[0].load_limit = 0.85;
  EXPECT_NO_THROW(check_bus_load(t, 1000.0));
}

}  // namespace
}  // namespace quadmpc::can
