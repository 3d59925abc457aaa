#include "drivers/process/shell_quote.hpp"

namespace hil::process {

std::string shell_quote(std::string_view arg) {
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
