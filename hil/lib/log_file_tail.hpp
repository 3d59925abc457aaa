// Whether a log file the run wrote ends where it should: with the last
// complete row (a newline-terminated line), never with a partial one (a
// process killed mid-write). Used for the summary of a run that did not
// complete (docs/safety.md): its CSVs and its bus log are read this way
// instead of CsvTable::read, which refuses a partial last row.
#pragma once

#include <cstddef>
#include <string>

namespace hil::runner {

struct LogFileTail {
  bool exists = false;
  std::string header;            ///< the first line (CSV header); empty for a headerless log
  std::size_t complete_rows = 0; ///< newline-terminated lines after the header
  std::string last_row;          ///< the last of them, without its newline
  bool partial_last_line = false;  ///< the file ends with a line without its newline
  /// Complete as a CSV: no partial line, and the last row has as many cells
  /// as the header (always true for a file without rows).
  bool csv_complete() const;
};

/// Reads `path`. `has_header`: the first line is a header (a CSV), not a
/// row (bus.log). A missing file gives exists = false. Throws nothing.
LogFileTail read_log_file_tail(const std::string& path, bool has_header);

/// Cells of a CSV line split at ','.
std::size_t csv_cell_count(const std::string& line);

/// The cell of `row` under column `name` of `header`; empty when either is missing.
std::string csv_cell(const std::string& header, const std::string& row, const std::string& name);

}  // namespace hil::runner
