#include <gtest/gtest.h>

#include <quadmpc/dds/command_lease.hpp>

namespace quadmpc::dds {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;
const ParticipantGuid kAlice = {1, 2, 3, 4}, kBob = {9, 9, 9, 9};

TEST(CommandLease, TheFirstCommanderHoldsItWhileItKeepsCommanding) {
  CommandLease lease(1.0);
  EXPECT_TRUE(lease.admit(kAlice, 0));
  EXPECT_FALSE(lease.admit(kBob, kSecond / 2));
  EXPECT_TRUE(lease.admit(kAlice, kSecond));  // renews until 2 s
  EXPECT_FALSE(lease.admit(kBob, 2 * kSecond - 1));
  EXPECT_TRUE(lease.held_by(kAlice));
  EXPECT_DOUBLE_EQ(lease.renewed_ago_s(kSecond + kSecond / 4), 0.25);
}

TEST(CommandLease, PassesOnWhenItExpiresOrItsHolderLeaves) {
  CommandLease lease(1.0);
  ASSERT_TRUE(lease.admit(kAlice, 0));
  EXPECT_TRUE(lease.admit(kBob, kSecond + 1));  // Alice fell silent for longer than the lease
  EXPECT_TRUE(lease.held_by(kBob));
  EXPECT_FALSE(lease.admit(kAlice, kSecond + 2));
  lease.release();  // Bob left the domain
  EXPECT_TRUE(lease.admit(kAlice, kSecond + 3));
}

TEST(CommandLease, ZeroDisablesArbitration) {
  CommandLease lease(0.0);
  EXPECT_FALSE(lease.enabled());
  EXPECT_TRUE(lease.admit(kAlice, 0));
  EXPECT_TRUE(lease.admit(kBob, 1));
}

TEST(CommandLease, GuidsPrintAsCyclonePrintsThem) {
  ParticipantGuid g{};
  g[0] = 0xab;
  g[15] = 0x01;
  EXPECT_EQ(to_string(g), "ab000000:00000000:00000000:00000001");
}

}  // namespace
}  // namespace quadmpc::dds
