#include "hil/lib/log_file_tail.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace hil::runner;

namespace {
std::string write_file(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_tail_" + name)).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}
}  // namespace

TEST(LogFileTail, ACsvEndingWithItsLastRowIsComplete) {
  const auto t = read_log_file_tail(write_file("a.csv", "k,t_s,x\n0,0.004,1.5\n1,0.008,2.5\n"), true);
  EXPECT_TRUE(t.exists);
  EXPECT_EQ(t.header, "k,t_s,x");
  EXPECT_EQ(t.complete_rows, 2u);
  EXPECT_EQ(t.last_row, "1,0.008,2.5");
  EXPECT_FALSE(t.partial_last_line);
  EXPECT_TRUE(t.csv_complete());
  EXPECT_EQ(csv_cell(t.header, t.last_row, "t_s"), "0.008");
  EXPECT_EQ(csv_cell(t.header, t.last_row, "nope"), "");
}

TEST(LogFileTail, ALineWithoutItsNewlineIsPartialAndNotCounted) {
  const auto t = read_log_file_tail(write_file("b.csv", "k,t_s,x\n0,0.004,1.5\n1,0.0"), true);
  EXPECT_EQ(t.complete_rows, 1u);
  EXPECT_EQ(t.last_row, "0,0.004,1.5");
  EXPECT_TRUE(t.partial_last_line);
  EXPECT_FALSE(t.csv_complete());
}

TEST(LogFileTail, ALastRowShortOfCellsIsNotAComplete) {
  EXPECT_FALSE(read_log_file_tail(write_file("c.csv", "k,t_s,x\n0,0.004\n"), true).csv_complete());
  EXPECT_TRUE(read_log_file_tail(write_file("d.csv", "k,t_s,x\n"), true).csv_complete()) << "a header alone";
}

TEST(LogFileTail, AHeaderlessLogCountsEveryLineAndAMissingFileDoesNotExist) {
  const auto t = read_log_file_tail(write_file("bus.log", "(1.000000) vcan0 080#\n(1.001000) vcan0 181#00\n"), false);
  EXPECT_EQ(t.complete_rows, 2u);
  EXPECT_EQ(t.last_row, "(1.001000) vcan0 181#00");
  EXPECT_FALSE(read_log_file_tail("/nonexistent-dir/x.csv", true).exists);
}
