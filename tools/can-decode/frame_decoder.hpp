// Names every frame the cell puts on the bus and shows its content in SI
// units, for can-decode. The layouts come from the protocol libraries:
//   NMT, SYNC, EMCY, heartbeat, COB-IDs    hil::canopen (nmt, sync, emcy, heartbeat, common)
//   PDO payloads                           hil::canopen::PdoPayload with the default CST
//                                          mappings of hil::cia402 (drive_object_dictionary);
//                                          a CAN FD TPDO1 of 16+ bytes: the FD layout with
//                                          the load-side encoder (docs/bus.md)
//   wire units -> rad, rad/s, N·m          hil::cia402::DriveScaling
//   controlword / statusword               hil::cia402 power_state_machine
//   SDO object names and types             the drive's object dictionary
//   sensor frames, status bits, K matrix   hil::ati (protocol, status_word, gauge_model)
//
// The decoder keeps a little state taken from the log itself: the sensor's
// calibration (MATRIX_ROW replies, COUNTS_PER_UNIT, UNIT_CODES seen during
// bring-up), the pending first READ_SG reply, the row of the last
// MATRIX_ROW request and SDO segmented uploads in progress. The wrench it
// shows is K·sg without a bias: the tare is the controller's and never on
// the bus.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "drivers/ati/gauge_model.hpp"
#include "drivers/ati/protocol.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "tools/can-decode/cell_bus.hpp"

namespace hil::tools {

/// Result of decoding one frame.
struct DecodedFrame {
  std::string name;  ///< what the frame is: "TPDO1 node 1", "SYNC", "F/T READ_SG reply 1/2", "unknown"
  std::string text;  ///< its content: "position 1.570796 rad (39100 counts), ..."
};

class FrameDecoder {
 public:
  /// Throws DecodeConfigError if `bus` does not validate. Setup path.
  explicit FrameDecoder(CellBus bus);

  /// Names and decodes one frame; updates the state described above.
  /// Never throws: a frame that does not fit its ID's layout is named and
  /// described as malformed with its raw bytes.
  DecodedFrame decode(const can::CanFrame& frame);

  /// The name of a frame without looking at or changing any state (for the
  /// bus-load breakdown). Never throws.
  std::string name(const can::CanFrame& frame) const;

  /// True once the six matrix rows and COUNTS_PER_UNIT have been seen.
  bool sensor_calibrated() const { return si_matrix_.has_value(); }
  /// K (SI per gauge count) built from the log, if calibrated.
  const std::optional<ati::Matrix6d>& sensor_si_matrix() const { return si_matrix_; }

  const CellBus& bus() const { return bus_; }

 private:
  struct SdoUpload {
    std::uint16_t index = 0;
    std::uint8_t subindex = 0;
    std::vector<std::uint8_t> data;
  };

  DecodedFrame decode_nmt(const can::CanFrame& f) const;
  DecodedFrame decode_sync(const can::CanFrame& f) const;
  DecodedFrame decode_emcy(const can::CanFrame& f) const;
  DecodedFrame decode_pdo(const can::CanFrame& f, bool transmit, unsigned k, std::uint8_t node) const;
  DecodedFrame decode_analog_pdo(const can::CanFrame& f, bool transmit, unsigned k) const;
  DecodedFrame decode_sdo(const can::CanFrame& f, bool request, std::uint8_t node);
  DecodedFrame decode_heartbeat(const can::CanFrame& f, std::uint8_t node) const;
  std::string load_text(const canopen::PdoPayload& p) const;  // 0x60E4:01 / 0x60E5:01 in SI
  DecodedFrame decode_sensor(const can::CanFrame& f);

  std::string object_label(std::uint16_t index, std::uint8_t sub) const;
  std::string sdo_value(std::uint16_t index, std::uint8_t sub, const std::uint8_t* data,
                        std::size_t n) const;
  void update_calibration();
  std::string sensor_name(const can::CanFrame& f) const;

  CellBus bus_;
  canopen::ObjectDictionary drive_od_;
  // Sensor state from the log.
  std::optional<ati::SgFirstReply> sg_first_;
  std::optional<int> matrix_row_requested_;
  std::array<std::array<bool, 3>, 6> matrix_seen_{};
  ati::Matrix6f matrix_ = ati::Matrix6f::Zero();
  std::optional<ati::CountsPerUnit> counts_;
  ati::UnitCodes units_{};  // N and N-m until UNIT_CODES is seen
  bool units_seen_ = false;
  bool set_cal_pending_ = false;
  std::optional<ati::Matrix6d> si_matrix_;
  // SDO segmented uploads per node.
  std::map<std::uint8_t, SdoUpload> uploads_;
};

/// "DE AD BE EF" (upper-case hex bytes separated by spaces; "-" if empty).
std::string hex_bytes(std::span<const std::uint8_t> bytes);

}  // namespace hil::tools
