#include "drivers/ati/id_collision.hpp"

#include <gtest/gtest.h>

#include "drivers/ati/ati_error.hpp"

using namespace hil::ati;

namespace {
const std::uint8_t kDrives[] = {1, 2};
constexpr std::uint8_t kMaster = 0x7F;
}  // namespace

TEST(AtiIdCollision, CellBaseIsFree) {
  EXPECT_TRUE(find_id_collisions(0x01, kDrives, kMaster).empty());
  EXPECT_NO_THROW(require_no_id_collision(0x01, kDrives, kMaster));
}

TEST(AtiIdCollision, FactoryBaseIsRefusedNamingBothIdsAndTheService) {
  try {
    require_no_id_collision(0x20, kDrives, kMaster);
    FAIL() << "no throw";
  } catch (const AtiConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ATI base 0x20 uses 0x201 which is RPDO1 of CANopen node 1"), std::string::npos) << m;
    EXPECT_NE(m.find("choose e.g. base 0x01"), std::string::npos) << m;
  }
  const auto c = find_id_collisions(0x20, kDrives, kMaster);
  ASSERT_EQ(c.size(), 2u);  // 0x201 node 1, 0x202 node 2
  EXPECT_EQ(c[1].can_id, 0x202u);
  EXPECT_EQ(c[1].use.node, 2);
}

TEST(AtiIdCollision, EveryPredefinedServiceIsChecked) {
  // base -> the first colliding ID and the service expected there, for node 1.
  struct Case { std::uint8_t base; std::uint32_t id; const char* service; };
  const Case cases[] = {
      {0x00, 0x000, "NMT"},      {0x08, 0x080, "SYNC"},     {0x08, 0x081, "EMCY"},
      {0x10, 0x100, "TIME"},     {0x18, 0x181, "TPDO1"},    {0x28, 0x281, "TPDO2"},
      {0x38, 0x381, "TPDO3"},    {0x48, 0x481, "TPDO4"},    {0x30, 0x301, "RPDO2"},
      {0x40, 0x401, "RPDO3"},    {0x50, 0x501, "RPDO4"},    {0x58, 0x581, "SDO server->client (tx)"},
      {0x60, 0x601, "SDO client->server (rx)"},             {0x70, 0x701, "heartbeat"},
  };
  const std::uint8_t node1[] = {1};
  for (const auto& k : cases) {
    const auto c = find_id_collisions(k.base, node1, kMaster);
    bool found = false;
    for (const auto& x : c) found = found || (x.can_id == k.id && x.use.service == k.service);
    EXPECT_TRUE(found) << "base " << int(k.base) << " should collide at " << k.id << " (" << k.service << ")";
  }
}

TEST(AtiIdCollision, MastersHeartbeatCollides) {
  try {
    require_no_id_collision(0x77, kDrives, kMaster);  // 0x770..0x77F holds 0x77F
    FAIL() << "no throw";
  } catch (const AtiConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("0x77F which is heartbeat of CANopen node 127"), std::string::npos)
        << e.what();
  }
}

TEST(AtiIdCollision, BadNodeIdIsRefused) {
  const std::uint8_t bad[] = {0};
  EXPECT_THROW(find_id_collisions(0x01, bad, kMaster), AtiConfigError);
}
