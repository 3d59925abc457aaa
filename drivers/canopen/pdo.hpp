// Device-side PDOs (CiA 301, 7.2.2): RPDO 1..4 and TPDO 1..4 configured by
// the OD records 0x1400/0x1600 and 0x1800/0x1A00.
//
// Transmission types: TPDO 0 (at SYNC if the data changed), 1..240 (every
// n-th SYNC), 0xFE/0xFF (event-driven: sent when the packed bytes change,
// or on request via on_change(), no more often than the inhibit time
// (sub 3, 100 us) allows; also every event timer period (sub 5, ms) if set).
// RPDO 0..240 (synchronous: data latched at reception, written into the OD
// at the next SYNC, CiA 301 7.2.2.2.2) and 0xFE/0xFF (written at once).
// Written means through the OD's checked path with origin kRpdo, so the
// device's write hooks fire.
//
// PDOs are exchanged only in NMT Operational (the owner calls
// set_operational). Mapping and COB-ID changes over SDO follow the
// standard procedure and are checked by write hooks:
//   - mapping entries and sub 0 only while not Operational (else 0x08000022),
//     and only while the PDO is invalid (COB-ID bit 31 set) with sub 0 = 0
//     for entries (else 0x06010000 unsupported access);
//   - each entry must exist (0x06020000 / 0x06090011), be PDO-mappable with
//     a fitting access and bit length (0x06040041; dummies 0x0002..0x0007
//     allowed), total <= 64 bits (0x06040042) when sub 0 = n is written
//     (512 bits on CAN FD);
//   - a valid PDO's COB-ID cannot be changed except by setting bit 31;
//     29-bit COB-IDs and IDs > 0x7FF are refused (0x06090030); the inhibit
//     time cannot change while valid (0x06090030); transmission types
//     241..253 are refused (0x06090030; RTR-only PDOs are not supported).
// Writes with origin kLocal (the device's own setup) bypass the mapping
// state checks but not the entry validation at reload().
//
// CAN FD (CiA 1301; PdoFrameFormat, pdo_mapping.hpp): with an FD format the
// TPDOs go as FD frames (BRS as set), padded with zeros to the next FD
// length, and a mapping may hold up to 512 bits. Received RPDOs are taken
// in either frame format: shorter than the mapping is refused (0x8210);
// longer than the mapping (classic frame) or than its padded FD length (FD
// frame) is processed and reported (0x8220). With the classic format
// (default) every frame and check is that of classic CAN.
// Time is a parameter (`now_us`); the engine never reads a clock.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/pdo_mapping.hpp"

namespace hil::canopen {

/// Counters for diagnostics and tests.
struct PdoStatistics {
  std::uint32_t rpdos_received = 0;
  std::uint32_t rpdos_short = 0;       ///< shorter than mapping: ignored, EMCY 0x8210
  std::uint32_t rpdos_long = 0;        ///< longer than mapping: processed, EMCY 0x8220
  std::uint32_t rpdo_write_refused = 0;  ///< an OD write hook refused an RPDO value
  can::SendCounters tpdo_sends;        ///< TPDOs sent / failed, last failure's status
};

class PdoEngine {
 public:
  /// Binds to `od` (which must contain the communication objects) and
  /// installs its write hooks. `emcy` (optional) receives 0x8210 / 0x8220
  /// reports. Throws CanopenError on an invalid node ID or missing records.
  /// Setup path.
  /// `format`: how the TPDOs go on the wire and how long a mapping may be.
  PdoEngine(ObjectDictionary& od, can::CanBus& bus, NodeId node_id, EmcyProducer* emcy = nullptr,
            PdoFrameFormat format = {});
  PdoEngine(const PdoEngine&) = delete;
  PdoEngine& operator=(const PdoEngine&) = delete;

  /// Re-reads all PDO records from the OD (after an NMT reset restored the
  /// defaults). Invalid default mappings leave the PDO disabled and are
  /// listed by configuration_errors(). Never throws.
  void reload() noexcept;
  /// Human-readable problems found by the last reload (empty when fine).
  const std::vector<std::string>& configuration_errors() const { return config_errors_; }

  /// PDOs are processed only while operational. Leaving Operational drops
  /// latched synchronous RPDO data.
  void set_operational(bool operational) noexcept;
  bool operational() const { return operational_; }

  /// Processes a frame; true if it is the COB-ID of a valid RPDO (whether
  /// operational or not). Never throws; may run in the cycle.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us);

  /// At SYNC, step 1: writes the synchronous RPDO data latched since the
  /// previous SYNC into the OD (write hooks fire). Returns how many RPDOs
  /// were applied. Never throws.
  unsigned apply_sync_rpdos(std::uint64_t now_us) noexcept;
  /// At SYNC, step 3 (after the application sampled its inputs into the
  /// OD): sends the synchronous TPDOs due at this SYNC (type 1..240 by
  /// their SYNC count, type 0 if changed). Returns how many were sent.
  /// Never throws.
  unsigned send_sync_tpdos(std::uint64_t now_us) noexcept;

  /// Event-driven TPDOs: sends those whose packed data changed or that were
  /// requested by on_change(), once the inhibit time since the last send has
  /// passed; and those whose event timer expired. Returns how many were sent.
  /// Never throws; call it after the application updated its OD values and
  /// periodically (timers).
  unsigned process(std::uint64_t now_us) noexcept;

  /// Marks TPDO k (1..4) for sending at the next process() even if its data
  /// did not change (subject to the inhibit time). Out-of-range k ignored.
  void on_change(unsigned k) noexcept;

  /// Event-driven TPDO k is sent when the mapped object (index, sub)
  /// changes, not on a change of any other mapped data (CiA 402: TPDO2
  /// {statusword, torque actual} on a statusword change only). An object
  /// not in the current mapping means "any mapped data" again. Setup path.
  void set_event_trigger(unsigned k, std::uint16_t index, std::uint8_t subindex) noexcept;

  /// The current mapping of RPDO/TPDO k as configured (empty if k is out of range).
  PdoMapping rpdo_mapping(unsigned k) const;
  PdoMapping tpdo_mapping(unsigned k) const;

  const PdoStatistics& statistics() const { return stats_; }
  const PdoFrameFormat& frame_format() const { return format_; }

 private:
  using Bytes = std::array<std::uint8_t, can::kMaxFdLength>;
  struct Mapped {
    std::uint16_t index = 0;
    std::uint8_t subindex = 0;
    std::uint8_t bits = 0;
    bool dummy = false;
  };
  struct Pdo {
    bool valid = false;
    std::uint32_t cob_id = 0;
    std::uint8_t transmission_type = 0xFF;
    std::uint16_t inhibit_100us = 0;
    std::uint16_t event_timer_ms = 0;
    std::vector<Mapped> map;
    std::size_t bytes = 0;
    // TPDO runtime
    unsigned sync_count = 0;
    bool requested = false;
    bool have_sent = false;
    std::uint64_t last_sent_us = 0;
    std::uint64_t event_timer_start_us = 0;
    Bytes last_data{};
    std::uint16_t trigger_index = 0;  // 0: any mapped data
    std::uint8_t trigger_subindex = 0;
    // RPDO runtime
    bool latched = false;
    Bytes latch{};
    bool length_error = false;
  };

  static bool trigger_changed(const Pdo& p, const Bytes& data) noexcept;
  void install_hooks();
  SdoAbortCode check_comm_write(bool tpdo, unsigned k, const OdWrite& w) const noexcept;
  SdoAbortCode check_map_write(bool tpdo, unsigned k, const OdWrite& w) const noexcept;
  SdoAbortCode check_entry(bool tpdo, std::uint32_t raw) const noexcept;
  bool load(bool tpdo, unsigned k, std::string* error) noexcept;
  std::size_t pack(const Pdo& p, Bytes& out) const noexcept;
  void unpack(const Pdo& p, const std::uint8_t* data) noexcept;
  bool transmit(Pdo& p, const Bytes& data, std::uint64_t now_us) noexcept;
  std::string too_long(bool tpdo, unsigned k, std::size_t bits) const;

  ObjectDictionary& od_;
  can::CanBus& bus_;
  NodeId node_id_;
  EmcyProducer* emcy_;
  PdoFrameFormat format_;
  bool operational_ = false;
  std::array<Pdo, od::kPdoCount> rpdo_{};
  std::array<Pdo, od::kPdoCount> tpdo_{};
  std::vector<std::string> config_errors_;
  PdoStatistics stats_;
};

}  // namespace hil::canopen
