// The files of the model-only figures (`hil lift-band`, `hil workspace`,
// `hil gains --map`): a CSV written whole, and its PNG drawn by a script in
// tools/ run with the system Python and its Debian matplotlib (as for
// tools/report.py). Setup path, not for a cycle.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace hil::runner {

/// Writes `text` to `path`; throws std::runtime_error naming the path.
void write_text_file(const std::filesystem::path& path, const std::string& text);

/// Runs `/usr/bin/python3 script args... csv png` (120 s at most). A
/// failure is a warning, never an error: exit 3 means no matplotlib (the
/// CSV is written anyway), any other failure is logged with its output.
void plot_csv(const std::filesystem::path& script, const std::vector<std::string>& args,
              const std::filesystem::path& csv, const std::filesystem::path& png) noexcept;

}  // namespace hil::runner
