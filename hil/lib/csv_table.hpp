// A CSV file with a header row, read into named columns (the logs the
// controller and the plant write). Numeric cells become doubles; a column
// with any non-numeric cell is kept as text.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace hil::runner {

class CsvTable {
 public:
  /// Reads `path`. Throws std::runtime_error naming the file and line when
  /// it is missing or a row has the wrong number of cells.
  static CsvTable read(const std::string& path);

  std::size_t rows() const { return rows_; }
  bool has(const std::string& column) const { return text_.count(column) > 0; }
  /// Numeric column; throws std::runtime_error naming the column and file.
  const std::vector<double>& numbers(const std::string& column) const;
  const std::vector<std::string>& text(const std::string& column) const;

 private:
  std::string path_;
  std::size_t rows_ = 0;
  std::map<std::string, std::vector<std::string>> text_;
  std::map<std::string, std::vector<double>> numbers_;
};

}  // namespace hil::runner
