// The can-utils text forms of a frame, printed and parsed in one place.
//
//   compact (cansend / candump -L / candump -l):
//     123#DEADBEEF      standard ID, 3 hex digits
//     1F334455#0011     extended ID, 8 hex digits
//     123#R  123#R5     remote request (optional DLC)
//     123##1DEADBEEF    CAN FD, one hex flags nibble (1 = BRS, 2 = ESI)
//     data bytes may be separated by '.' on input (cansend accepts it)
//   log line (candump -l file, candump -L stdout):
//     (1436509052.249713) vcan0 123#DEADBEEF
//   screen line (plain candump stdout):
//     "  vcan0  123   [4]  DE AD BE EF"   "  vcan0  123  [64]  00 11 ..."
//     "  vcan0  123   [0]  remote request"
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "drivers/can/can_frame.hpp"

namespace hil::can {

/// A text line that is not a valid frame in the expected form. The message
/// quotes the line and says what is wrong.
class CandumpParseError : public Error {
 public:
  explicit CandumpParseError(const std::string& what, std::error_code code = Errc::kParse)
      : Error(code, what) {}
};

/// `123#DEADBEEF`-style text of a frame (exactly what `candump -L` prints).
std::string to_compact(const CanFrame& frame);
/// Parse the compact form; throws CandumpParseError.
CanFrame parse_compact(std::string_view text);

/// One entry of a `candump -l` log.
struct LogEntry {
  double timestamp_s = 0.0;  ///< seconds since the epoch, as in the log
  std::string interface;
  CanFrame frame;
};

/// `(1436509052.249713) vcan0 123#DEADBEEF` (microsecond resolution).
std::string to_log_line(const LogEntry& entry);
/// Parse a log line; throws CandumpParseError.
LogEntry parse_log_line(std::string_view line);

/// Parse a line of plain `candump IFACE` output; the timestamp is 0 unless
/// the line starts with candump -t a's "(seconds)". Throws CandumpParseError.
LogEntry parse_screen_line(std::string_view line);

/// Parse any of the three line forms (log, screen, bare compact). Blank
/// lines and lines starting with '#' give std::nullopt.
std::optional<LogEntry> parse_any_line(std::string_view line);

}  // namespace hil::can
