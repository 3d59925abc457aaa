// Every CAN identifier a cell's devices use, as data, and the one check that
// refuses a layout where two users share an identifier or two CANopen nodes
// share a node ID. The scenario reader (through DeviceList::validate), the
// plant and controller sessions and the emulators (ft-emu, drive-emu) call
// it before anything is sent. Setup path only (allocates, throws).
//
//   CiA 301 predefined connection set (7.3.5), 11-bit IDs:
//     global:      NMT 0x000, SYNC 0x080, TIME 0x100 (reserved; not produced here)
//     node n:      EMCY 0x080+n, TPDO1..4 0x180/0x280/0x380/0x480+n,
//                  RPDO1..4 0x200/0x300/0x400/0x500+n, SDO server->client
//                  0x580+n, SDO client->server 0x600+n, heartbeat 0x700+n
//     the nodes:   every drive, the CiA 401 analog module (sensor_kind =
//                  "cia401_analog") and the master (the controller)
//   ATI Net CAN OEM: (base << 4) | opcode, opcode 0x0..0xF (16 IDs)
//
// On CAN FD (devices.can_fd) the PDOs keep their COB-IDs (CiA 1301): an FD
// frame and a classic frame with one identifier collide all the same. No
// configuration key remaps a PDO COB-ID: the controller writes the
// predefined ones (drivers/canopen/pdo_config.hpp, cob_id = 0).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "drivers/cell/device_list.hpp"

namespace hil::cell {

/// One CANopen node of the cell and where its node ID comes from.
struct NodeUser {
  std::uint8_t node_id = 0;  ///< 1..127
  std::string role;          ///< "drive", "CiA 401 analog module", "master", "CANopen"
  std::string detail;        ///< e.g. "joint 1 \"base\"", "the controller"; may be empty
  std::string key;           ///< the key or option that sets the ID: "devices.drive[1].node_id", "--node-id"
  bool fd_pdos = false;      ///< its PDOs go as CAN FD frames (the drives with devices.can_fd; named so)
};

/// The ATI board of a cell and where its base comes from.
struct AtiUser {
  std::uint8_t base = 0x01;  ///< 0..0x7F
  std::string key;           ///< "devices.sensor_base", "--base"
};

/// Everything that places identifiers on a cell's bus.
struct CanIdLayout {
  std::vector<NodeUser> nodes;  ///< the master first, then the drives in joint order, then the module
  std::optional<AtiUser> ati;   ///< the ATI board, if the cell has one
};

/// One user of one CAN identifier.
struct CanIdUser {
  std::uint32_t can_id = 0;  ///< 11-bit identifier
  std::string service;       ///< "RPDO1", "READ_SG reply 2", "SYNC", ...
  std::string device;        ///< "drive node 1 (joint 1 \"base\", devices.drive[1].node_id)", ...
  std::string key;           ///< the key that moves it; empty for an identifier fixed by CiA 301
  bool ati = false;          ///< one of the ATI board's 16 IDs
};

/// Two users of one identifier.
struct CanIdCollision {
  std::uint32_t can_id = 0;
  CanIdUser first, second;  ///< in can_id_users() order
};

/// The layout of a device list: master (devices.master_node_id), drives
/// (devices.drive[j].node_id), the CiA 401 module (devices.sensor_node_id)
/// or the ATI board (devices.sensor_base), and devices.can_fd.
CanIdLayout can_id_layout(const DeviceList& devices);

/// Every identifier every user of `layout` uses: NMT, SYNC and TIME, each
/// node's predefined set, the ATI board's 16 IDs. In that order.
std::vector<CanIdUser> can_id_users(const CanIdLayout& layout);

/// Every pair of users sharing an identifier, lowest identifier first.
std::vector<CanIdCollision> find_can_id_collisions(const CanIdLayout& layout);

/// Throws DeviceListError, the message starting with the key to change:
/// for a node ID outside 1..127 or an ATI base above 0x7F; for a node ID
/// used twice, naming both users, the COB-IDs they would share and a free
/// node ID for either key; else for the lowest shared identifier, naming
/// it, both users and a fix, e.g. "devices.sensor_base: CAN ID 0x201:
/// READ_SG reply 2 of the ATI sensor (base 0x20, devices.sensor_base) and
/// RPDO1 of drive node 1 (joint 1 "base", devices.drive[1].node_id) (and 1
/// more shared ID: 0x202); choose devices.sensor_base = 0x01".
void require_free_can_id_layout(const CanIdLayout& layout);
/// The same for a device list's layout.
void require_free_can_id_layout(const DeviceList& devices);

}  // namespace hil::cell
