// Reads candump text (plain `candump IFACE` screen lines, `candump -L`,
// `candump -l` logs or bare `123#...`; hil::can::parse_any_line) line by
// line and writes one decoded line per frame:
//
//   (1436509052.249713) vcan0 181 [8] TPDO1 node 1: position 1.570796 rad (39100 counts), ...
//   (1436509052.250713) vcan0 181 [16 FD BRS] TPDO1 node 1: ...; load-side position ...
//
// CAN FD frames (candump `ID##F<data>`, F the flags nibble) are marked
// "FD" (and "BRS" with bit-rate switching) beside their length.
// The timestamp is kept when the input had one. A line that is not a frame
// is reported on the error stream as "line N: ..." and skipped; decoding
// goes on.
#pragma once

#include <cstddef>
#include <istream>
#include <ostream>
#include <vector>

#include "drivers/can/can_frame.hpp"
#include "tools/can-decode/frame_decoder.hpp"

namespace hil::tools {

struct LogDecodeSummary {
  std::size_t lines = 0;      ///< lines read
  std::size_t frames = 0;     ///< frames decoded
  std::size_t malformed = 0;  ///< lines reported and skipped
  std::vector<can::CanFrame> recorded;  ///< every frame, in order (if asked to keep them)
};

/// Decodes `in` to `out`; malformed lines go to `err`. With `keep_frames`
/// the frames are also returned (for --bus-load). Never throws for bad
/// input lines; stream errors are the caller's.
LogDecodeSummary decode_log(std::istream& in, std::ostream& out, std::ostream& err,
                            FrameDecoder& decoder, bool keep_frames = false);

}  // namespace hil::tools
