// The cell's CAN ID layout check: every kind of collision (ATI board
// against each CiA 301 predefined COB-ID, node IDs shared by drives, the
// master and the CiA 401 module, CAN FD PDOs), each refused naming both
// users and a fix. Expected IDs are written from CiA 301's predefined
// connection set (7.3.5) and ATI's (base << 4) | opcode, not computed.
#include "drivers/cell/can_id_layout.hpp"

#include <gtest/gtest.h>

#include <toml++/toml.h>

#include "drivers/cell/device_list_reader.hpp"

namespace hil::cell {
namespace {

std::string refusal(const DeviceList& d) {
  try {
    require_free_can_id_layout(d);
  } catch (const DeviceListError& e) {
    return e.what();
  }
  return "";
}

std::string refusal(const CanIdLayout& layout) {
  try {
    require_free_can_id_layout(layout);
  } catch (const DeviceListError& e) {
    return e.what();
  }
  return "";
}

DeviceList pagilla_at_base(std::uint8_t base) {
  DeviceList d = robot_devices("pagilla");
  d.sensor.base = base;
  return d;
}

// Drives at nodes 1..n (the Pagilla robot's names for the first two).
DeviceList drives_1_to(unsigned n, std::uint8_t base) {
  DeviceList d = pagilla_at_base(base);
  d.drives.resize(n);
  for (unsigned j = 0; j < n; ++j) {
    d.drives[j].node_id = static_cast<std::uint8_t>(j + 1);
    if (j >= 2) d.drives[j].name = "j" + std::to_string(j + 1);
  }
  return d;
}

TEST(CanIdLayout, TheShippedCellsAreFree) {
  for (const char* model : {"pagilla", "fivebar", "elastic2link"}) {
    EXPECT_TRUE(find_can_id_collisions(can_id_layout(robot_devices(model))).empty()) << model;
    EXPECT_EQ(refusal(robot_devices(model)), "") << model;
  }
}

TEST(CanIdLayout, TheFactoryBaseIsRefusedNamingBothUsersOfTheFirstIdAndAFreeBase) {
  EXPECT_EQ(refusal(pagilla_at_base(0x20)),
            "devices.sensor_base: CAN ID 0x201: READ_SG reply 2 of the ATI sensor (base 0x20, devices.sensor_base) "
            "and RPDO1 of drive node 1 (joint 1 \"base\", devices.drive[1].node_id) (and 1 more shared ID: 0x202); "
            "choose devices.sensor_base = 0x01");
}

TEST(CanIdLayout, TheFactoryBaseMeetsRpdo1OfDrivesOneToFour) {
  const auto c = find_can_id_collisions(can_id_layout(drives_1_to(4, 0x20)));
  ASSERT_EQ(c.size(), 4u);
  const std::uint32_t ids[] = {0x201, 0x202, 0x203, 0x204};
  const char* sensor[] = {"READ_SG reply 2", "MATRIX_ROW request and reply 1", "MATRIX_ROW reply 2",
                          "MATRIX_ROW reply 3"};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(c[k].can_id, ids[k]);
    EXPECT_EQ(c[k].first.service, "RPDO1") << k;  // the nodes come before the board in can_id_users()
    EXPECT_EQ(c[k].first.key, "devices.drive[" + std::to_string(k + 1) + "].node_id");
    EXPECT_EQ(c[k].second.service, sensor[k]) << k;
    EXPECT_TRUE(c[k].second.ati);
  }
  EXPECT_NE(refusal(drives_1_to(4, 0x20)).find("(and 3 more shared IDs: 0x202, 0x203, 0x204)"), std::string::npos);
  EXPECT_NE(refusal(drives_1_to(6, 0x20)).find("(and 5 more shared IDs: 0x202, 0x203, 0x204, 0x205, ...)"),
            std::string::npos)
      << refusal(drives_1_to(6, 0x20));
}

TEST(CanIdLayout, EveryPredefinedCobIdOfADriveIsChecked) {
  // base -> an ID of its 16 and the drive-node-1 (or global) service there.
  struct Case {
    std::uint8_t base;
    std::uint32_t id;
    const char* service;
  };
  const Case cases[] = {
      {0x00, 0x000, "NMT"},   {0x08, 0x080, "SYNC"},  {0x08, 0x081, "EMCY"},  {0x10, 0x100, "TIME"},
      {0x18, 0x181, "TPDO1"}, {0x28, 0x281, "TPDO2"}, {0x38, 0x381, "TPDO3"}, {0x48, 0x481, "TPDO4"},
      {0x20, 0x201, "RPDO1"}, {0x30, 0x301, "RPDO2"}, {0x40, 0x401, "RPDO3"}, {0x50, 0x501, "RPDO4"},
      {0x58, 0x581, "SDO server->client"},            {0x60, 0x601, "SDO client->server"},
      {0x70, 0x701, "heartbeat"},
  };
  for (const auto& k : cases) {
    const auto c = find_can_id_collisions(can_id_layout(drives_1_to(1, k.base)));
    bool found = false;
    for (const auto& x : c) found = found || (x.can_id == k.id && x.first.service == k.service && x.second.ati);
    EXPECT_TRUE(found) << "base " << int(k.base) << " should meet " << k.service << " at " << k.id;
    const std::string m = refusal(drives_1_to(1, k.base));
    EXPECT_EQ(m.rfind("devices.sensor_base: CAN ID ", 0), 0u) << m;
    EXPECT_NE(m.find("; choose devices.sensor_base = 0x01"), std::string::npos) << m;
  }
  EXPECT_EQ(refusal(drives_1_to(1, 0x00)).rfind("devices.sensor_base: CAN ID 0x000: READ_SG request and reply 1 of "
                                                "the ATI sensor (base 0x00, devices.sensor_base) and NMT of the master",
                                                0),
            0u)
      << refusal(drives_1_to(1, 0x00));
}

TEST(CanIdLayout, TheMastersHeartbeatAndItsOtherCobIdsAreChecked) {
  EXPECT_NE(refusal(pagilla_at_base(0x77))
                .find("CAN ID 0x77F: FIRMWARE of the ATI sensor (base 0x77, devices.sensor_base) and heartbeat of "
                      "master node 127 (the controller, devices.master_node_id)"),
            std::string::npos)
      << refusal(pagilla_at_base(0x77));
  DeviceList d = pagilla_at_base(0x58);
  d.master_node_id = 0x05;  // SDO server->client of node 5: 0x585 (0x581, 0x582: the drives')
  bool found = false;
  for (const auto& c : find_can_id_collisions(can_id_layout(d)))
    found = found || (c.can_id == 0x585 && c.first.service == "SDO server->client" &&
                      c.first.device == "master node 5 (the controller, devices.master_node_id)" &&
                      c.second.service == "SERIAL");
  EXPECT_TRUE(found);
}

TEST(CanIdLayout, DrivesSharingANodeIdAreRefusedNamingBothAndTheirCobIds) {
  DeviceList d = robot_devices("pagilla");
  d.drives[1].node_id = 1;
  EXPECT_EQ(refusal(d),
            "devices.drive[2].node_id: node 1 is already used by devices.drive[1].node_id: the drive (joint 2 "
            "\"elbow\") and the drive (joint 1 \"base\") would share every COB-ID of node 1 (EMCY 0x081, TPDO1 "
            "0x181, RPDO1 0x201, SDO 0x581/0x601, heartbeat 0x701); choose devices.drive[2].node_id = 2 (or "
            "devices.drive[1].node_id = 2)");
}

TEST(CanIdLayout, TheSuggestedNodeIsFreeOfTheOtherNodesAndOfTheAtiBoard) {
  DeviceList d = drives_1_to(4, 0x01);
  d.drives[1].node_id = 1;
  d.drives[2].node_id = 1;  // three drives at node 1: drive 2 is named, node 2 is free
  EXPECT_NE(refusal(d).find("; choose devices.drive[2].node_id = 2 (or devices.drive[1].node_id = 2)"),
            std::string::npos)
      << refusal(d);
  d = drives_1_to(2, 0x01);
  d.drives[0].node_id = 0x10;
  d.drives[1].node_id = 0x10;
  d.master_node_id = 0x7F;
  // Base 0x01 (0x010..0x01F) holds no COB-ID: node 1 it is. With the board
  // at 0x18 (0x180..0x18F: TPDO1 of nodes 1..15) and node 16 taken by the
  // other drive, node 17 (TPDO1 0x191) is the first free one.
  EXPECT_NE(refusal(d).find("; choose devices.drive[2].node_id = 1 (or devices.drive[1].node_id = 1)"),
            std::string::npos)
      << refusal(d);
  d.sensor.base = 0x18;
  EXPECT_NE(refusal(d).find("; choose devices.drive[2].node_id = 17 (or devices.drive[1].node_id = 17)"),
            std::string::npos)
      << refusal(d);
}

TEST(CanIdLayout, ADriveAtTheMastersNodeIdIsRefused) {
  DeviceList d = robot_devices("pagilla");
  d.drives[1].node_id = 127;
  EXPECT_EQ(refusal(d),
            "devices.drive[2].node_id: node 127 is already used by devices.master_node_id: the drive (joint 2 "
            "\"elbow\") and the master (the controller) would share every COB-ID of node 127 (EMCY 0x0FF, TPDO1 "
            "0x1FF, RPDO1 0x27F, SDO 0x5FF/0x67F, heartbeat 0x77F); choose devices.drive[2].node_id = 2 (or "
            "devices.master_node_id = 2)");  // nodes 127 and 1 in use
}

TEST(CanIdLayout, TheFivebarsAnalogModuleIsCheckedAgainstTheDrivesAndTheMaster) {
  DeviceList d = robot_devices("fivebar");
  const auto users = can_id_users(can_id_layout(d));
  bool module_tpdo1 = false;
  for (const auto& u : users)
    module_tpdo1 = module_tpdo1 || (u.can_id == 0x183 && u.service == "TPDO1" &&
                                    u.device == "CiA 401 analog module node 3 (the force sensor, devices.sensor_node_id)");
  EXPECT_TRUE(module_tpdo1) << "the module's TPDO1 (its analog inputs) is a user";
  d.sensor.node_id = 2;
  EXPECT_EQ(refusal(d),
            "devices.sensor_node_id: node 2 is already used by devices.drive[2].node_id: the CiA 401 analog module "
            "(the force sensor) and the drive (joint 2 \"motor2\") would share every COB-ID of node 2 (EMCY 0x082, "
            "TPDO1 0x182, RPDO1 0x202, SDO 0x582/0x602, heartbeat 0x702); choose devices.sensor_node_id = 3 (or "
            "devices.drive[2].node_id = 3)");
  d = robot_devices("fivebar");
  d.master_node_id = 3;
  EXPECT_EQ(refusal(d).rfind("devices.sensor_node_id: node 3 is already used by devices.master_node_id: ", 0), 0u)
      << refusal(d);
  d = robot_devices("fivebar");
  d.drives[0].node_id = 3;
  EXPECT_EQ(refusal(d).rfind("devices.sensor_node_id: node 3 is already used by devices.drive[1].node_id: ", 0), 0u)
      << refusal(d);
}

TEST(CanIdLayout, CanFdPdosKeepTheirCobIdsAndAreNamedSo) {
  DeviceList d = pagilla_at_base(0x18);
  d.can_fd = true;
  EXPECT_EQ(refusal(d),
            "devices.sensor_base: CAN ID 0x181: READ_SG reply 2 of the ATI sensor (base 0x18, devices.sensor_base) "
            "and TPDO1 (CAN FD) of drive node 1 (joint 1 \"base\", devices.drive[1].node_id) (and 1 more shared ID: "
            "0x182); choose devices.sensor_base = 0x01");
}

TEST(CanIdLayout, IdsOutOfRangeAreRefusedByKey) {
  DeviceList d = robot_devices("pagilla");
  d.master_node_id = 0;
  EXPECT_EQ(refusal(d), "devices.master_node_id: 0 is not a CANopen node ID (1..127)");
  d = robot_devices("fivebar");
  d.sensor.node_id = 128;
  EXPECT_EQ(refusal(d), "devices.sensor_node_id: 128 is not a CANopen node ID (1..127)");
  EXPECT_EQ(refusal(pagilla_at_base(0x80)).rfind("devices.sensor_base: ATI base 0x80 does not fit in 7 bits", 0), 0u);
}

TEST(CanIdLayout, AProgramsOptionsNameTheFixAsAnOption) {
  const CanIdLayout layout{{{0x7F, "master", "", "--master-node"}, {1, "CANopen", "", "--nodes"}},
                           AtiUser{0x20, "--base"}};
  EXPECT_EQ(refusal(layout),
            "--base: CAN ID 0x201: READ_SG reply 2 of the ATI sensor (base 0x20, --base) and RPDO1 of CANopen "
            "node 1 (--nodes); choose --base 0x01");
  const CanIdLayout drive{{{0x7F, "master", "", "--master-node"}, {0x7F, "drive", "this drive", "--node-id"}},
                          std::nullopt};
  EXPECT_EQ(refusal(drive).rfind("--node-id: node 127 is already used by --master-node: the drive (this drive) and "
                                 "the master would share every COB-ID of node 127",
                                 0),
            0u)
      << refusal(drive);
  EXPECT_NE(refusal(drive).find("; choose --node-id 1 (or --master-node 1)"), std::string::npos) << refusal(drive);
}

TEST(CanIdLayout, DeviceListValidateRunsTheLayoutCheck) {
  try {
    pagilla_at_base(0x20).validate();
    FAIL() << "base 0x20 accepted";
  } catch (const DeviceListError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("devices.sensor_base: CAN ID 0x201: ", 0), 0u) << e.what();
  }
}

TEST(DeviceListReader, AKeyOfTheOtherSensorKindIsRefusedNotIgnored) {
  for (const char* key : {"sensor_base = 0x20", "sensor_streaming = true"}) {
    try {
      read_device_list(toml::parse(std::string("[devices]\n") + key + "\n"), "fivebar.toml", "fivebar");
      ADD_FAILURE() << "the five-bar's CiA 401 cell took " << key;
    } catch (const DeviceListError& e) {
      EXPECT_NE(std::string(e.what()).find("is for sensor_kind = \"ati_netcanoem\""), std::string::npos) << e.what();
    }
  }
  try {
    read_device_list(toml::parse("[devices]\nsensor_node_id = 3\n"), "pagilla.toml", "pagilla");
    ADD_FAILURE() << "the ATI cell took sensor_node_id";
  } catch (const DeviceListError& e) {
    EXPECT_NE(std::string(e.what()).find("pagilla.toml: devices.sensor_node_id: is for sensor_kind = \"cia401_analog\""),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hil::cell
