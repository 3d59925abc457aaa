#include "hil/lib/csv_table.hpp"

#include <charconv>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace hil::runner {
namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}
}  // namespace

CsvTable CsvTable::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  CsvTable t;
  t.path_ = path;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + " is empty (no header row)");
  const auto header = split(line);
  for (const auto& h : header) t.text_[h];
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " +
                               std::to_string(cells.size()) + " cells, header has " +
                               std::to_string(header.size()));
    for (std::size_t i = 0; i < cells.size(); ++i) t.text_[header[i]].push_back(cells[i]);
    ++t.rows_;
  }
  for (const auto& [name, cells] : t.text_) {
    std::vector<double> v;
    v.reserve(cells.size());
    bool numeric = true;
    for (const auto& c : cells) {
      double x = 0;
      const auto r = std::from_chars(c.data(), c.data() + c.size(), x);
      if (r.ec != std::errc() || r.ptr != c.data() + c.size()) {
        if (c == "nan") x = std::numeric_limits<double>::quiet_NaN();
        else { numeric = false; break; }
      }
      v.push_back(x);
    }
    if (numeric) t.numbers_[name] = std::move(v);
  }
  return t;
}

const std::vector<double>& CsvTable::numbers(const std::string& column) const {
  const auto it = numbers_.find(column);
  if (it == numbers_.end())
    throw std::runtime_error(path_ + ": no numeric column '" + column + "'");
  return it->second;
}

const std::vector<std::string>& CsvTable::text(const std::string& column) const {
  const auto it = text_.find(column);
  if (it == text_.end()) throw std::runtime_error(path_ + ": no column '" + column + "'");
  return it->second;
}

}  // namespace hil::runner
