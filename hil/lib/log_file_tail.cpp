#include "hil/lib/log_file_tail.hpp"

#include <fstream>
#include <vector>

namespace hil::runner {
namespace {

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',') cells.emplace_back();
    else cells.back().push_back(c);
  }
  return cells;
}

}  // namespace

bool LogFileTail::csv_complete() const {
  if (partial_last_line) return false;
  return complete_rows == 0 || csv_cell_count(last_row) == csv_cell_count(header);
}

std::size_t csv_cell_count(const std::string& line) { return cells_of(line).size(); }

std::string csv_cell(const std::string& header, const std::string& row, const std::string& name) {
  const auto names = cells_of(header), cells = cells_of(row);
  for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i)
    if (names[i] == name) return cells[i];
  return "";
}

LogFileTail read_log_file_tail(const std::string& path, bool has_header) {
  LogFileTail tail;
  std::ifstream in(path, std::ios::binary);
  if (!in) return tail;
  tail.exists = true;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    // getline also returns a last line without its newline: eof tells.
    if (in.eof()) {
      tail.partial_last_line = !line.empty();
      break;
    }
    if (first && has_header) tail.header = line;
    else {
      ++tail.complete_rows;
      tail.last_row = line;
    }
    first = false;
  }
  return tail;
}

}  // namespace hil::runner
