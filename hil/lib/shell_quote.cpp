#include "hil/lib/shell_quote.hpp"

#include <cctype>
#include <string_view>

namespace hil::runner {
namespace {
bool plain_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) ||
         std::string_view("_@%+=:,./-").find(c) != std::string_view::npos;
}
}  // namespace

std::string shell_quote(const std::string& arg) {
  bool plain = !arg.empty();
  for (char c : arg) plain = plain && plain_char(c);
  if (plain) return arg;
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string shell_join(const std::vector<std::string>& args) {
  std::string joined;
  for (const auto& a : args) joined += (joined.empty() ? "" : " ") + shell_quote(a);
  return joined;
}

}  // namespace hil::runner
