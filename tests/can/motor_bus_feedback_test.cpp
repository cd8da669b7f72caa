// What MotorBus takes as feedback: the replay clock (replay_clock.hpp: its frame, the clock
// frames a log gets from with_replay_clock, the bus taking frames up to a clock frame and
// keeping the rest), and the plausibility check that drops replies jumping farther than their
// motor can move.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <thread>

#include "alloc_counter.hpp"
#include "free_udp_port.hpp"
#include "quadmpc/can/candump_log.hpp"
#include "quadmpc/can/motor_bus.hpp"
#include "quadmpc/can/replay_clock.hpp"

namespace quadmpc::can {
namespace {

TEST(ReplayClockFrame, CarriesTheLogTimeInMicroseconds) {
  for (const std::int64_t t :
       {std::int64_t{0}, std::int64_t{1}, std::int64_t{1797114413552050}, kMaxReplayClockUs}) {
    const CanFrame f = make_replay_clock_frame(t);
    EXPECT_TRUE(f.extended());
    EXPECT_EQ(f.id, kReplayClockId);
    ASSERT_EQ(read_replay_clock_frame(f), t);
  }
  EXPECT_EQ(read_replay_clock_frame(make_replay_clock_frame(-5)), 0);
  EXPECT_EQ(read_replay_clock_frame(make_replay_clock_frame(kMaxReplayClockUs + 9)),
            kMaxReplayClockUs);
}

TEST(ReplayClockFrame, AnyOtherFrameIsNotOne) {
  const CanFrame clock = make_replay_clock_frame(1234);
  CanFrame f = clock;
  f.flags = 0;  // a standard frame with the clock's low 11 bits: a motor's
  f.id &= kStandardIdMask;
  EXPECT_FALSE(read_replay_clock_frame(f));
  f = clock;
  f.data[0] = 0x00;  // another device's frame on the same extended ID
  EXPECT_FALSE(read_replay_clock_frame(f));
  f = clock;
  f.len = 7;
  EXPECT_FALSE(read_replay_clock_frame(f));
  f = clock;
  f.flags |= kFrameRemote;
  EXPECT_FALSE(read_replay_clock_frame(f));
  f = clock;
  f.id = kReplayClockId + 1;
  EXPECT_FALSE(read_replay_clock_frame(f));
}

LogRecord record(std::int64_t t_us, const std::string& interface, std::uint32_t id) {
  LogRecord r;
  r.seconds = t_us / 1'000'000;
  r.microseconds = static_cast<std::int32_t>(t_us % 1'000'000);
  r.interface = interface;
  const std::uint8_t bytes[2] = {static_cast<std::uint8_t>(id), 0x55};
  r.frame = make_classic_frame(id, bytes);
  return r;
}

std::int64_t stampUs(const LogRecord& r) {
  return r.seconds * 1'000'000 + r.microseconds;
}

// "FL 0x11 @300" for a frame, "FL clock @1000" for a clock frame.
std::string describe(const std::vector<LogRecord>& log, std::int64_t t0) {
  std::ostringstream s;
  for (const LogRecord& r : log) {
    s << r.interface;
    if (const auto c = read_replay_clock_frame(r.frame)) {
      s << " clock " << *c - t0;
      EXPECT_EQ(stampUs(r), *c) << "a clock frame is stamped with its time";
    } else {
      s << ' ' << r.frame.id << " @" << stampUs(r) - t0;
    }
    s << "; ";
  }
  return s.str();
}

TEST(WithReplayClock, BracketsEveryFrameByTheClockStepsAroundItsStampThroughSilence) {
  const std::int64_t t0 = 1797114413552050;
  // Out of order across the two buses, and with a stale clock frame from an earlier pass.
  std::vector<LogRecord> log = {record(t0, "FL", 1), record(t0 + 1000, "FR", 3),
                                record(t0 + 300, "FL", 2), record(t0 + 3500, "FL", 4),
                                record(t0 + 1000, "FL", 5)};
  LogRecord stale = record(t0 + 200, "FL", 0);
  stale.frame = make_replay_clock_frame(t0 + 7);
  log.push_back(stale);
  const std::vector<LogRecord> out = with_replay_clock(log, 1000);
  EXPECT_EQ(describe(out, t0),
            "FL 1 @0; FL clock 0; FR clock 0; "
            "FL 2 @300; FR 3 @1000; FL 5 @1000; FL clock 1000; FR clock 1000; "
            "FL clock 2000; FR clock 2000; "  // nothing in between: time still passes
            "FL clock 3000; FR clock 3000; "
            "FL 4 @3500; FL clock 4000; FR clock 4000; ");
  // Clocking a clocked log changes nothing.
  EXPECT_EQ(describe(with_replay_clock(out, 1000), t0), describe(out, t0));
  EXPECT_THROW(with_replay_clock(log, 0), std::invalid_argument);
  EXPECT_TRUE(with_replay_clock({}, 1000).empty());
}

TEST(WithReplayClock, ItsFramesGoThroughTheCandumpFormat) {
  LogRecord r;
  r.seconds = 1797114413;
  r.microseconds = 552050;
  r.interface = "vcan0";
  r.frame = make_replay_clock_frame(1797114413552050);
  const std::string line = format_candump_line(r);
  EXPECT_NE(line.find("1FFFFC10#C1"), std::string::npos) << line;
  LogRecord back;
  ASSERT_EQ(parse_candump_line(line, back).kind, LineKind::kRecord);
  EXPECT_EQ(read_replay_clock_frame(back.frame), 1797114413552050);
}

constexpr const char* kTable = R"(
buses: [{name: FL, spec: can0}]
motors:
  - {joint: FL_hip_joint, bus: FL, can_id: 1, master_id: 0x11, model: DM-J8009}
)";

class MotorBusFeedback : public ::testing::Test {
 protected:
  MotorBusFeedback()
      : table_(parse_motor_table(kTable)),
        spec_(test::new_udp_spec()),
        codec_(table_.motors[0].ranges) {}

  CanFrame reply(double position) {
    MitFeedback fb;
    fb.id_nibble = 1;
    fb.status = MotorStatus::kEnabled;
    fb.position = position;
    CanFrame f;
    codec_.encode_feedback(0x11, fb, f);
    return f;
  }

  // Sends the frames from the motors' side and waits until the listener has them queued.
  void send(CanBus& motors, std::vector<CanFrame> frames) {
    ASSERT_EQ(motors.send(frames).sent, frames.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  MotorTable table_;
  std::string spec_;
  DamiaoMitCodec codec_;
};

TEST_F(MotorBusFeedback, TakesFramesUpToTheClockFrameAndKeepsTheRestInOrder) {
  MotorBus bus(table_, 0, spec_,
               MotorBusOptions{.replay_clock = true, .receive_buffer_bytes = 1 << 20});
  auto motors = open_can_bus(spec_);
  // Two steps of the log's time in one burst: a player running ahead of the listener.
  send(*motors, {reply(0.1), make_replay_clock_frame(1000), reply(0.2), reply(0.3),
                 make_replay_clock_frame(2000), reply(0.4)});
  EXPECT_EQ(bus.replay_clock_us(), kNoReplayClock);
  std::size_t taken = 0;
  {
    quadmpc::test::AllocationScope scope;
    taken = bus.poll_feedback_to_clock(1000);
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_EQ(taken, 1u);
  EXPECT_EQ(bus.replay_clock_us(), 1000);
  EXPECT_NEAR(bus.feedback(0).joint.position, 0.1, 1e-3);
  EXPECT_EQ(bus.poll_feedback_to_clock(2000), 2u);
  EXPECT_EQ(bus.replay_clock_us(), 2000);
  EXPECT_NEAR(bus.feedback(0).joint.position, 0.3, 1e-3);
  EXPECT_EQ(bus.poll_feedback_to_clock(3000), 1u);  // no clock 3000 yet: everything there is
  EXPECT_EQ(bus.replay_clock_us(), 2000);
  EXPECT_NEAR(bus.feedback(0).joint.position, 0.4, 1e-3);
  EXPECT_EQ(bus.feedback(0).count, 4u);
  EXPECT_EQ(bus.counters().replay_clock_frames, 2u);
  EXPECT_EQ(bus.counters().foreign_frames, 0u);
}

TEST_F(MotorBusFeedback, ABusNotAskedForTheClockFiltersItsFramesOut) {
  MotorBus bus(table_, 0, spec_);
  auto motors = open_can_bus(spec_);
  send(*motors, {reply(0.1), make_replay_clock_frame(1000), reply(0.2)});
  EXPECT_EQ(bus.poll_feedback(), 2u);
  EXPECT_EQ(bus.replay_clock_us(), kNoReplayClock);
  EXPECT_EQ(bus.counters().replay_clock_frames, 0u);
  EXPECT_NEAR(bus.feedback(0).joint.position, 0.2, 1e-3);
}

// DM-J8009's velocity range is 45 rad/s: between two polls 10 ms apart a reply may be up to
// 45 * (0.010 + 0.002) + 0.05 = 0.59 rad from the one before it.
TEST_F(MotorBusFeedback, DropsAReplyThatJumpsFartherThanItsMotorCanMove) {
  MotorBus bus(table_, 0, spec_);
  auto motors = open_can_bus(spec_);
  const std::int64_t t0 = 1'000'000'000;
  send(*motors, {reply(0.10)});
  ASSERT_EQ(bus.poll_feedback(t0), 1u);
  send(*motors, {reply(0.65)});  // 0.55 rad in 10 ms: within reach
  ASSERT_EQ(bus.poll_feedback(t0 + 10'000'000), 1u);
  EXPECT_NEAR(bus.feedback(0).joint.position, 0.65, 1e-3);
  send(*motors, {reply(1.30), reply(0.66)});  // 0.65 rad in 10 ms: not; the true one after it is
  {
    quadmpc::test::AllocationScope scope;
    EXPECT_EQ(bus.poll_feedback(t0 + 20'000'000), 1u);
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_NEAR(bus.feedback(0).joint.position, 0.66, 1e-3);
  EXPECT_EQ(bus.counters().implausible_jumps, 1u);
  EXPECT_EQ(bus.counters().rejected(), 1u);
  // After a second's silence the motor may be anywhere within reach of 45 rad/s: taken.
  send(*motors, {reply(-3.0)});
  EXPECT_EQ(bus.poll_feedback(t0 + 1'020'000'000), 1u);
  EXPECT_NEAR(bus.feedback(0).joint.position, -3.0, 1e-3);
  // Without the caller's time there is nothing to check against.
  send(*motors, {reply(3.0)});
  EXPECT_EQ(bus.poll_feedback(), 1u);
  EXPECT_EQ(bus.counters().implausible_jumps, 1u);
  EXPECT_EQ(bus.feedback(0).count, 5u);
}

}  // namespace
}  // namespace quadmpc::can
