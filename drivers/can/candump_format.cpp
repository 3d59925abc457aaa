#include "drivers/can/candump_format.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <vector>

namespace hil::can {
namespace {

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

std::uint32_t parse_hex_id(std::string_view digits, std::string_view line) {
  if (digits.empty() || digits.size() > 8)
    throw CandumpParseError("bad CAN ID in " + quoted(line) + ": expected 3 or 8 hex digits");
  std::uint32_t id = 0;
  for (char c : digits) {
    int v = hex_value(c);
    if (v < 0) throw CandumpParseError("bad CAN ID in " + quoted(line) + ": '" + c + "' is not hex");
    id = id << 4 | static_cast<std::uint32_t>(v);
  }
  return id;
}

// The ID token of either form: 3 digits a standard ID (at most 0x7FF),
// more an extended one (at most 0x1FFFFFFF), as candump prints them.
void parse_frame_id(std::string_view digits, std::string_view line, CanFrame& f) {
  f.id = parse_hex_id(digits, line);
  f.extended = digits.size() > 3;
  if (!f.extended && f.id > kMaxStandardId)
    throw CandumpParseError("standard ID above 0x7FF in " + quoted(line));
  if (f.extended && f.id > kMaxExtendedId)
    throw CandumpParseError("extended ID above 0x1FFFFFFF in " + quoted(line));
}

// Hex bytes, optionally separated by '.', appended to `out`.
void parse_hex_bytes(std::string_view s, std::string_view line, std::vector<std::uint8_t>& out) {
  std::size_t i = 0;
  while (i < s.size()) {
    if (s[i] == '.') { ++i; continue; }
    if (i + 1 >= s.size())
      throw CandumpParseError("odd number of hex digits in data of " + quoted(line));
    int hi = hex_value(s[i]), lo = hex_value(s[i + 1]);
    if (hi < 0 || lo < 0)
      throw CandumpParseError("bad data byte '" + std::string(s.substr(i, 2)) + "' in " + quoted(line));
    out.push_back(static_cast<std::uint8_t>(hi << 4 | lo));
    i += 2;
  }
}

void append_hex(std::string& out, std::uint32_t v, int digits) {
  static const char* k = "0123456789ABCDEF";
  for (int d = digits - 1; d >= 0; --d) out.push_back(k[(v >> (4 * d)) & 0xF]);
}

}  // namespace

std::string to_compact(const CanFrame& f) {
  std::string s;
  append_hex(s, f.id, f.extended ? 8 : 3);
  s.push_back('#');
  if (f.fd) {
    s.push_back('#');
    append_hex(s, (f.bitrate_switch ? 1u : 0u) | (f.error_state_indicator ? 2u : 0u), 1);
  } else if (f.rtr) {
    s.push_back('R');
    if (f.length) append_hex(s, f.length, 1);
    return s;
  }
  for (std::size_t i = 0; i < f.length; ++i) append_hex(s, f.data[i], 2);
  return s;
}

CanFrame parse_compact(std::string_view text) {
  const std::string_view line = text;
  text = trim(text);
  const auto hash = text.find('#');
  if (hash == std::string_view::npos)
    throw CandumpParseError("no '#' in " + quoted(line) + " (expected e.g. 123#DEADBEEF)");
  const auto id_digits = text.substr(0, hash);
  CanFrame f;
  parse_frame_id(id_digits, line, f);
  std::string_view rest = text.substr(hash + 1);
  std::vector<std::uint8_t> bytes;
  if (!rest.empty() && rest.front() == '#') {
    f.fd = true;
    if (rest.size() < 2) throw CandumpParseError("CAN FD flags nibble missing in " + quoted(line));
    int flags = hex_value(rest[1]);
    // 1 = BRS, 2 = ESI, 4 = FDF (set by newer kernels on every FD frame;
    // implied by '##', so accepted and ignored).
    if (flags < 0 || flags > 7)
      throw CandumpParseError("bad CAN FD flags in " + quoted(line) + " (1 = BRS, 2 = ESI, 4 = FDF)");
    f.bitrate_switch = flags & 1;
    f.error_state_indicator = flags & 2;
    parse_hex_bytes(rest.substr(2), line, bytes);
    if (!is_valid_fd_length(bytes.size()))
      throw CandumpParseError("illegal CAN FD length " + std::to_string(bytes.size()) + " in " +
                              quoted(line) + " (legal: 0..8, 12, 16, 20, 24, 32, 48, 64)");
  } else if (!rest.empty() && (rest.front() == 'R' || rest.front() == 'r')) {
    f.rtr = true;
    if (rest.size() > 1) {
      int dlc = hex_value(rest[1]);
      if (dlc < 0 || dlc > 8 || rest.size() > 2)
        throw CandumpParseError("bad remote-request DLC in " + quoted(line));
      f.length = static_cast<std::uint8_t>(dlc);
    }
    return f;
  } else {
    parse_hex_bytes(rest, line, bytes);
    if (bytes.size() > kMaxClassicLength)
      throw CandumpParseError(std::to_string(bytes.size()) + " data bytes in classic frame " +
                              quoted(line) + " (at most 8; CAN FD uses '##')");
  }
  f.length = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return f;
}

std::string to_log_line(const LogEntry& e) {
  char ts[40];
  const double whole = static_cast<double>(static_cast<long long>(e.timestamp_s));
  long long usec = static_cast<long long>((e.timestamp_s - whole) * 1e6 + 0.5);
  long long sec = static_cast<long long>(whole);
  if (usec >= 1000000) { usec -= 1000000; ++sec; }
  std::snprintf(ts, sizeof ts, "(%lld.%06lld) ", sec, usec);
  return std::string(ts) + e.interface + " " + to_compact(e.frame);
}

LogEntry parse_log_line(std::string_view line) {
  std::string_view s = trim(line);
  if (s.empty() || s.front() != '(')
    throw CandumpParseError("log line " + quoted(line) + " does not start with '(timestamp)'");
  const auto close = s.find(')');
  if (close == std::string_view::npos)
    throw CandumpParseError("unterminated timestamp in " + quoted(line));
  LogEntry e;
  const std::string ts(s.substr(1, close - 1));
  char* end = nullptr;
  e.timestamp_s = std::strtod(ts.c_str(), &end);
  if (ts.empty() || end != ts.c_str() + ts.size())
    throw CandumpParseError("bad timestamp '" + ts + "' in " + quoted(line));
  s = trim(s.substr(close + 1));
  const auto space = s.find_first_of(" \t");
  if (space == std::string_view::npos)
    throw CandumpParseError("log line " + quoted(line) + " lacks 'IFACE FRAME'");
  e.interface = std::string(s.substr(0, space));
  e.frame = parse_compact(trim(s.substr(space)));
  return e;
}

LogEntry parse_screen_line(std::string_view line) {
  std::string_view s = trim(line);
  LogEntry e;
  if (!s.empty() && s.front() == '(') {
    const auto close = s.find(')');
    if (close == std::string_view::npos)
      throw CandumpParseError("unterminated timestamp in " + quoted(line));
    e.timestamp_s = std::strtod(std::string(s.substr(1, close - 1)).c_str(), nullptr);
    s = trim(s.substr(close + 1));
  }
  // Tokens: IFACE ID [LEN] bytes... | remote request
  std::vector<std::string_view> tok;
  while (!s.empty()) {
    const auto sp = s.find_first_of(" \t");
    tok.push_back(s.substr(0, sp));
    if (sp == std::string_view::npos) break;
    s = trim(s.substr(sp));
  }
  if (tok.size() < 3 || tok[2].size() < 3 || tok[2].front() != '[' || tok[2].back() != ']')
    throw CandumpParseError("not a candump line: " + quoted(line) +
                            " (expected 'IFACE ID [LEN] DATA...')");
  e.interface = std::string(tok[0]);
  CanFrame& f = e.frame;
  parse_frame_id(tok[1], line, f);
  const std::string len_text(tok[2].substr(1, tok[2].size() - 2));
  const bool digits = !len_text.empty() && len_text.size() <= 2 &&
                      std::all_of(len_text.begin(), len_text.end(), [](char c) { return c >= '0' && c <= '9'; });
  const int length = digits ? std::atoi(len_text.c_str()) : -1;
  if (length < 0 || length > 64)
    throw CandumpParseError("bad length '" + len_text + "' in " + quoted(line) + " (expected [0]..[8] or [12]..[64])");
  // candump prints FD lengths as two digits "[12]"; classic as "[8]".
  f.fd = len_text.size() == 2;
  if (tok.size() >= 5 && tok[3] == "remote" && tok[4] == "request") {
    // A remote frame is classic CAN: DLC 0..8, printed as one digit.
    if (f.fd || length > 8)
      throw CandumpParseError("remote request with length [" + len_text + "] in " + quoted(line) +
                              " (a remote frame is classic CAN, [0]..[8])");
    f.rtr = true;
    f.length = static_cast<std::uint8_t>(length);
    return e;
  }
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 3; i < tok.size(); ++i) {
    if (tok[i].front() == '\'') break;  // ASCII column of candump -a
    parse_hex_bytes(tok[i], line, bytes);
  }
  if (static_cast<int>(bytes.size()) != length)
    throw CandumpParseError("length [" + len_text + "] but " + std::to_string(bytes.size()) +
                            " data bytes in " + quoted(line));
  if (f.fd && !is_valid_fd_length(bytes.size()))
    throw CandumpParseError("illegal CAN FD length in " + quoted(line));
  f.length = static_cast<std::uint8_t>(bytes.size());
  std::copy(bytes.begin(), bytes.end(), f.data.begin());
  return e;
}

std::optional<LogEntry> parse_any_line(std::string_view line) {
  const std::string_view s = trim(line);
  if (s.empty() || s.front() == '#') return std::nullopt;
  if (s.front() == '(') {
    // Log form has "IFACE ID#..." after the timestamp; screen form has "[LEN]".
    if (s.find('#') != std::string_view::npos) return parse_log_line(s);
    return parse_screen_line(s);
  }
  if (s.find('[') != std::string_view::npos) return parse_screen_line(s);
  LogEntry e;
  e.frame = parse_compact(s);
  return e;
}

}  // namespace hil::can
