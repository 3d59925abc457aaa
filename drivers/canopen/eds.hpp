// CiA 306 Electronic Data Sheet generated from an object dictionary, and a
// small INI reader plus an EDS-vs-OD check so a test (or a user) can verify
// that an EDS file and the OD it claims to describe agree.
//
// Sections: [FileInfo], [DeviceInfo] (identity from 0x1018, NrOfRXPDO/
// NrOfTXPDO from the PDO records present), [DummyUsage], [MandatoryObjects]
// (0x1000, 0x1001, 0x1018), [OptionalObjects] (other 0x1000..0x1FFF and
// 0x6000..0xFFFF), [ManufacturerObjects] (0x2000..0x5FFF), then one [XXXX]
// section per object and [XXXXsubY] per sub-index of arrays/records, with
// ParameterName, ObjectType (0x7 VAR, 0x8 ARRAY, 0x9 RECORD), SubNumber,
// DataType (0x0001 BOOLEAN .. 0x0009 VISIBLE_STRING), AccessType,
// DefaultValue, PDOMapping, LowLimit/HighLimit.
//
// Values are written resolved for the OD's node ID (e.g. TPDO1 COB-ID
// 0x00000181, not "$NODEID+0x180"): unsigned as hex, signed and REAL32 as
// decimal, strings verbatim.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/canopen/object_dictionary.hpp"

namespace hil::canopen {

struct EdsFileInfo {
  std::string file_name = "device.eds";
  std::string description = "generated from the object dictionary";
  std::string created_by = "hil::canopen";
  std::string creation_date = "01-01-2026";  ///< mm-dd-yyyy
  std::string creation_time = "12:00AM";     ///< hh:mm(AM|PM)
  std::string vendor_name = "hil";
  std::string product_name;                  ///< empty: 0x1008 default
  unsigned file_version = 1;
  unsigned file_revision = 0;
};

/// The EDS text for `od`. Throws OdError if the OD lacks 0x1000/0x1001/0x1018.
/// Setup path.
std::string generate_eds(const ObjectDictionary& od, const EdsFileInfo& info = {});
/// Writes generate_eds() to `path`; throws CanopenError naming the path on an I/O error.
void write_eds_file(const std::string& path, const ObjectDictionary& od, const EdsFileInfo& info = {});

/// Sections (names upper-cased, e.g. "1018SUB1") -> keys (as written) ->
/// values (trimmed). Comments (';'), blank lines ignored. Throws
/// CanopenError naming the line number for a line that is neither.
using IniFile = std::map<std::string, std::map<std::string, std::string>>;
IniFile parse_ini(std::string_view text);

/// Compares an EDS with an OD: every OD entry must have a section with the
/// same ParameterName, DataType, AccessType, PDOMapping and DefaultValue
/// (numerically), and every object section in the EDS must exist in the OD.
/// Returns one line per difference (empty when they agree). Throws
/// CanopenError if the text is not INI.
std::vector<std::string> compare_eds(const ObjectDictionary& od, std::string_view eds_text);

}  // namespace hil::canopen
