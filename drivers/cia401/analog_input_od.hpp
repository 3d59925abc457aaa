// The object dictionary of the emulated CiA 401 analogue input module
// (3 channels, 12-bit A/D, adc_model.hpp), as ONE table of data. The
// module (AnalogInputModule), the EDS file drivers/cia401/analog_input.eds
// and the master's default mapping all come from here;
// tests/drivers/cia401/analog_input_eds_test.cpp checks the committed EDS
// equals the text generated from this table.
//
// Objects (besides the CiA 301 communication objects 0x1000..0x1A03):
//   0x1000     device type  0x00040191: profile 401 (0x0191), bit 18 = analogue inputs
//   0x6401:1..3 read analogue input 16-bit  INTEGER16 ro mappable
//              (the 12-bit code LEFT-justified: value = code · 16, CiA 401)
//   0x6424:1..3 analogue input upper limit  INTEGER32 rw (over range at value ≥ limit;
//              default +32752, the upper rail)
//   0x6425:1..3 analogue input lower limit  INTEGER32 rw (over range at value ≤ limit;
//              default −32768, the lower rail)
// CiA 401 uses 0x6424/0x6425 as interrupt limits for event-driven TPDOs;
// this module's TPDO1 is synchronous, so they are the over-range
// thresholds of the EMCY (analog_input_module.hpp) instead.
// Default PDO: TPDO1 0x180+id {0x6401:01, 0x6401:02, 0x6401:03} 6 bytes,
// transmission type 1 (every SYNC). No RPDOs.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/canopen/common.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/pdo_mapping.hpp"

namespace hil::cia401 {

namespace obj {
inline constexpr std::uint16_t kReadAnalogInput16 = 0x6401;  ///< sub 1..3
inline constexpr std::uint16_t kUpperLimit = 0x6424;         ///< sub 1..3, INTEGER32
inline constexpr std::uint16_t kLowerLimit = 0x6425;         ///< sub 1..3, INTEGER32
}  // namespace obj

/// Number of analogue input channels (sub-indices 1..3 of 0x6401).
inline constexpr std::uint8_t kChannelCount = 3;
/// CiA 401 profile number in the low 16 bits of 0x1000.
inline constexpr std::uint16_t kProfile401 = 0x0191;
/// 0x1000 bit (of the high 16 bits) "analogue inputs present".
inline constexpr std::uint32_t kAnalogInputFunctionBit = 0x00040000;
/// Device type 0x1000 of this module.
inline constexpr std::uint32_t kAnalogInputDeviceType = kAnalogInputFunctionBit | kProfile401;

/// Default upper / lower over-range limits (0x6424 / 0x6425): the rails of
/// the left-justified 12-bit code.
inline constexpr std::int32_t kDefaultUpperLimit = 32752;
inline constexpr std::int32_t kDefaultLowerLimit = -32768;

/// EMCY error code of an analogue input over range (CiA 301 "voltage,
/// generic"; analog_input_module.hpp), register bit 2, byte 0 = channel mask.
inline constexpr std::uint16_t kEmcyInputOverRange = 0x3000;

/// TPDO1: {0x6401:01/16, 0x6401:02/16, 0x6401:03/16}.
canopen::PdoMapping default_tpdo1_mapping();

/// Parameters of one emulated module's OD (defaults are those written in
/// analog_input.eds, for node ID 3).
struct AnalogInputParameters {
  canopen::NodeId node_id = 3;
  std::string device_name = "hil CiA 401 analog input";
  std::uint32_t vendor_id = 0x00000000;  ///< none registered: an emulator
  std::uint32_t product_code = 0x00000401;
  std::uint32_t revision_number = 0x00010000;
  std::uint32_t serial_number = 0;
  std::uint16_t producer_heartbeat_ms = 0;  ///< 0x1017 default (the master sets it)
  std::int32_t upper_limit = kDefaultUpperLimit;  ///< 0x6424:1..3 default
  std::int32_t lower_limit = kDefaultLowerLimit;  ///< 0x6425:1..3 default

  /// Throws canopen::CanopenError naming the value for an invalid node ID
  /// or lower_limit ≥ upper_limit.
  void validate() const;
};

/// Builds the module's object dictionary: the CiA 301 communication objects
/// (TPDO1 as above) plus the CiA 401 objects of this file. Throws
/// canopen::CanopenError (validate) or canopen::OdError. Setup path.
canopen::ObjectDictionary make_analog_input_object_dictionary(const AnalogInputParameters& p = {});

/// The EDS text (CiA 306) of the module with `p`; analog_input.eds in this
/// folder is this text for the default parameters (a test checks it;
/// build/bin/cia401_print_eds prints it). Throws as
/// make_analog_input_object_dictionary.
std::string generate_analog_input_eds(const AnalogInputParameters& p = {});

}  // namespace hil::cia401
