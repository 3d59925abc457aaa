// Quoting arguments for a POSIX shell command line (`/bin/sh -c ...`), so a
// path with spaces, quotes or `$` reaches the program as one argument.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace hil::process {

/// `arg` as one POSIX shell word: as it is if it has only characters no
/// shell treats specially (letters, digits, `_@%+=:,./-`), else wrapped in
/// single quotes, each embedded
/// single quote written as '\'' (so `it's` becomes 'it'\''s', and the empty
/// string becomes ''). Nothing inside is expanded by the shell. Never throws
/// except std::bad_alloc; not for the cycle (allocates).
std::string shell_quote(std::string_view arg);

/// The words of `argv`, each shell_quote()d, joined by single spaces: a
/// command line that runs exactly `argv` under `/bin/sh -c`.
std::string shell_command(const std::vector<std::string>& argv);

}  // namespace hil::process
