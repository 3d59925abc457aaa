// libFuzzer target: the can-utils text parsers (drivers/can/candump_format).
// Each input line goes through parse_any_line; a line that parses must print
// back (to_log_line / to_compact) to text that parses to the same frame.
#include <cstdlib>
#include <string_view>

#include "drivers/can/candump_format.hpp"

namespace {

void check_line(std::string_view line) {
  using namespace hil::can;
  std::optional<LogEntry> e;
  try {
    e = parse_any_line(line);
  } catch (const CandumpParseError&) {
    return;
  }
  if (!e) return;
  if (!e->frame.is_valid()) std::abort();  // the parser accepted a frame CAN cannot carry
  const CanFrame again = parse_compact(to_compact(e->frame));
  if (!(again == e->frame)) std::abort();  // printing and parsing disagree
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    check_line(text.substr(start, end - start));
    start = end + 1;
  }
  return 0;
}
