#include "drivers/process/shell_quote.hpp"

#include <cctype>

namespace hil::process {
namespace {

// Characters no POSIX shell treats specially anywhere in a word.
bool plain_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
}

}  // namespace

std::string shell_quote(std::string_view arg) {
  bool plain = !arg.empty();
  for (const char c : arg) plain = plain && plain_char(c);
  if (plain) return std::string(arg);  // as typed: `build/bin/hil`, `workpiece.zeta_m=0.0025`
  std::string quoted = "'";
  for (const char c : arg) {
    if (c == '\'') quoted += "'\\''";  // close, escaped quote, reopen
    else quoted += c;
  }
  quoted += '\'';
  return quoted;
}

std::string shell_command(const std::vector<std::string>& argv) {
  std::string line;
  for (const auto& word : argv) {
    if (!line.empty()) line += ' ';
    line += shell_quote(word);
  }
  return line;
}

}  // namespace hil::process
