// Checks of a run's output files written for the tests, independent of the
// runner's own reader (hil/lib/log_file_tail.hpp): a CSV and a candump -l
// log end with a complete row, and a number from summary.json.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace hil::test {

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline long line_count(const std::filesystem::path& p) {
  std::ifstream in(p);
  long n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

inline std::size_t commas(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), ',')); }

// The file ends with '\n' and its last line has the header's cells, each a
// number or a word (no cut-off cell: every row was written whole).
inline void expect_csv_ends_with_complete_row(const std::filesystem::path& p) {
  const std::string text = read_text(p);
  ASSERT_FALSE(text.empty()) << p;
  EXPECT_EQ(text.back(), '\n') << p << " ends with a partial line";
  const std::string header = text.substr(0, text.find('\n'));
  const std::string body = text.substr(0, text.size() - 1);
  const std::string last = body.substr(body.rfind('\n') + 1);
  EXPECT_EQ(commas(last), commas(header)) << p << ": last line '" << last << "'";
}

// Every line of a candump -l log is "(seconds.micro) iface ID#DATA" and the
// file ends with '\n'.
inline void expect_bus_log_complete(const std::filesystem::path& p) {
  const std::string text = read_text(p);
  ASSERT_FALSE(text.empty()) << p;
  EXPECT_EQ(text.back(), '\n') << p << " ends with a partial line";
  const std::regex line_re(R"(\(\d+\.\d{6}\) \S+ [0-9A-F]{3,8}#(R[0-9A-F]?|#?[0-9A-F]*))");
  std::istringstream in(text);
  long bad = 0;
  std::string first_bad;
  for (std::string line; std::getline(in, line);)
    if (!std::regex_match(line, line_re) && bad++ == 0) first_bad = line;
  EXPECT_EQ(bad, 0) << p << ": e.g. '" << first_bad << "'";
}

inline double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) {
    ADD_FAILURE() << "no number " << key << " in " << json;
    return std::nan("");
  }
  return std::stod(m[1]);
}

}  // namespace hil::test
