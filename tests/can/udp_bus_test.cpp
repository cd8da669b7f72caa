// The conformance suite on the udp:// development transport, plus udp-specific behaviour:
// spec parsing, hub/client roles, malformed datagrams, and SocketCAN failing loudly on a
// kernel without CAN.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>

#include "bus_conformance.hpp"
#include "free_udp_port.hpp"
#include "quadmpc/can/can_bus.hpp"

namespace quadmpc::can::test {
namespace {

INSTANTIATE_TEST_SUITE_P(Udp, BusConformance,
                         ::testing::Values(BusUnderTest{"udp", &new_udp_spec, 2000}),
                         bus_test_name);

TEST(UdpBus, BadSpecsAreRejectedWithTheSpecInTheMessage) {
  for (const char* spec : {"udp://127.0.0.1:", "udp://127.0.0.1:0", "udp://127.0.0.1:70000",
                           "udp://10.0.0.1:5000", "udp://127.0.0.1:12ab", "tcp://x"}) {
    try {
      open_can_bus(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const CanOpenError& e) {
      EXPECT_NE(std::string(e.what()).find(spec), std::string::npos) << e.what();
    }
  }
}

TEST(UdpBus, MalformedDatagramsAreCountedAndDropped) {
  const std::string spec = new_udp_spec();
  auto hub = open_can_bus(spec);
  const int port = std::stoi(spec.substr(spec.rfind(':') + 1));
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(port));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const char junk[] = "not a frame";
  ::sendto(fd, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  // Right header, but len 9 on a classic frame.
  std::uint8_t bad[16 + 9] = {'Q', 'C', 'A', 'N', 1, 0, 0, 9, 0x11, 0, 0, 0};
  ::sendto(fd, bad, sizeof bad, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  ::close(fd);
  std::array<CanFrame, 4> out;
  std::size_t got = 0;
  for (int i = 0; i < 50 && hub->stats().malformed < 2; ++i) {
    hub->wait_readable(20);
    got += hub->receive(out).received;
  }
  EXPECT_EQ(got, 0u);
  EXPECT_EQ(hub->stats().malformed, 2u);
}

TEST(UdpBus, HubOnlyRefusesAPortSomeoneElseHoldsWhereTheDefaultJoinsIt) {
  const std::string spec = new_udp_spec();
  auto hub = open_can_bus(spec);
  BusOptions hub_only;
  hub_only.udp_hub_only = true;
  try {
    open_can_bus(spec, hub_only);
    ADD_FAILURE() << "a hub-only bus joined the hub already on " << spec;
  } catch (const CanOpenError& e) {
    EXPECT_NE(std::string(e.what()).find(spec), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("in use"), std::string::npos) << e.what();
  }
  // Without the option the second endpoint joins the first as a client: frames cross.
  auto client = open_can_bus(spec);
  CanFrame f;
  f.id = 0x12;
  f.len = 1;
  f.data[0] = 7;
  ASSERT_EQ(client->send(std::span<const CanFrame>(&f, 1)).sent, 1u);
  std::array<CanFrame, 2> out;
  std::size_t got = 0;
  for (int i = 0; i < 50 && got == 0; ++i) {
    hub->wait_readable(20);
    got += hub->receive(out).received;
  }
  ASSERT_EQ(got, 1u);
  EXPECT_EQ(out[0].id, 0x12u);
}

TEST(SocketCanBus, OpenFailsWithAMessageNamingTheInterface) {
  // On this project's CI kernel there is no CAN at all; inside the VM there is no "can7".
  try {
    open_can_bus("can7");
    FAIL() << "can7 opened";
  } catch (const CanOpenError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'can7'"), std::string::npos) << what;
    EXPECT_TRUE(what.find("no CAN support") != std::string::npos ||
                what.find("no such CAN interface") != std::string::npos)
        << what;
  }
  EXPECT_THROW(open_can_bus("this-name-is-too-long"), CanOpenError);
  EXPECT_THROW(open_can_bus(""), CanOpenError);
}

}  // namespace
}  // namespace quadmpc::can::test
