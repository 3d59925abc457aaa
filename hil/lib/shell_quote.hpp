// Quoting for a POSIX shell (sh, bash): what the runner prints for a user to
// paste (the tools/vcan-vm command) goes through here.
#pragma once

#include <string>
#include <vector>

namespace hil::runner {

/// `arg` as one shell word: unchanged when it holds only characters no
/// shell treats specially ([A-Za-z0-9_@%+=:,./-]), otherwise in single
/// quotes with each ' written as '\''. The empty string gives ''.
std::string shell_quote(const std::string& arg);

/// The words quoted with shell_quote() and joined by single spaces.
std::string shell_join(const std::vector<std::string>& args);

}  // namespace hil::runner
