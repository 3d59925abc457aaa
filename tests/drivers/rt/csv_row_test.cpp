#include "drivers/rt/csv_row.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace hil::rt {
namespace {

std::string printf_text(const char* fmt, double v) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

TEST(CsvRow, NumbersReadAsPrintfWritesThem) {
  std::vector<double> values = {0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -4.9e-324, 1e300, 123456789.0, 1234567890123.0,
                                0.000123456789, 45.000000001, std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity()};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  std::uniform_int_distribution<int> exponent(-12, 12);
  for (int i = 0; i < 20000; ++i) values.push_back(mantissa(rng) * std::pow(10.0, exponent(rng)));
  for (const double v : values) {
    CsvRow row;
    row.g(v, 9).g(v, 6).f(v, 6).f(v, 3);
    const std::string expected = printf_text("%.9g", v) + "," + printf_text("%.6g", v) + "," +
                                 printf_text("%.6f", v) + "," + printf_text("%.3f", v);
    ASSERT_EQ(std::string(row.view()), expected) << v;
    ASSERT_FALSE(row.overflow());
  }
}

TEST(CsvRow, IntegersTextAndSeparators) {
  CsvRow row;
  row.i(-42).s("constrained").i(0).s("").g(0.25, 9);
  EXPECT_EQ(std::string(row.view()), "-42,constrained,0,,0.25");
}

TEST(CsvRow, ALineThatDoesNotFitIsFlagged) {
  CsvRow row;
  for (int i = 0; i < 200; ++i) row.f(1e10, 6);  // 18 characters each: more than the buffer
  EXPECT_TRUE(row.overflow());
  EXPECT_LT(row.view().size(), 1024u);
}

}  // namespace
}  // namespace hil::rt
