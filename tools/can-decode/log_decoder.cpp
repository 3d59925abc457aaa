#include "tools/can-decode/log_decoder.hpp"

#include <cstdio>
#include <string>

#include "drivers/can/candump_format.hpp"

namespace hil::tools {

LogDecodeSummary decode_log(std::istream& in, std::ostream& out, std::ostream& err,
                            FrameDecoder& decoder, bool keep_frames) {
  LogDecodeSummary summary;
  std::string line;
  while (std::getline(in, line)) {
    ++summary.lines;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::optional<can::LogEntry> entry;
    try {
      entry = can::parse_any_line(line);
    } catch (const std::exception& e) {
      // CandumpParseError, or CanFrameError for an ID/length out of range.
      ++summary.malformed;
      err << "line " << summary.lines << ": skipped: " << e.what() << '\n';
      continue;
    }
    if (!entry) continue;  // blank line or comment
    ++summary.frames;
    const DecodedFrame d = decoder.decode(entry->frame);
    std::string head;
    if (entry->timestamp_s != 0.0) {
      char ts[40];
      std::snprintf(ts, sizeof ts, "(%.6f) ", entry->timestamp_s);
      head += ts;
    }
    if (!entry->interface.empty()) head += entry->interface + " ";
    char id[24];
    std::snprintf(id, sizeof id, entry->frame.extended ? "%08X" : "%03X", entry->frame.id);
    head += id;
    head += " [" + std::to_string(entry->frame.length) +
            (entry->frame.fd ? (entry->frame.bitrate_switch ? " FD BRS" : " FD") : "") + "] ";
    out << head << d.name;
    if (!d.text.empty()) out << ": " << d.text;
    out << '\n';
    if (keep_frames) summary.recorded.push_back(entry->frame);
  }
  return summary;
}

}  // namespace hil::tools
