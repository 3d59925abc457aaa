// hil/lib/json_text: numbers and strings as JSON text (RFC 8259).
#include "hil/lib/json_text.hpp"

#include <limits>

#include <gtest/gtest.h>

using hil::runner::json_number;
using hil::runner::json_string;

TEST(JsonText, NumbersHaveTenSignificantDigitsAndNonFiniteIsNull) {
  EXPECT_EQ(json_number(0.0), "0");
  EXPECT_EQ(json_number(-2.5), "-2.5");
  EXPECT_EQ(json_number(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(json_number(1234567.891234), "1234567.891");
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(json_number(-std::numeric_limits<double>::infinity()), "null");
}

TEST(JsonText, StringsEscapeQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_string("plain"), "\"plain\"");
  EXPECT_EQ(json_string("a \"b\" c\\d"), "\"a \\\"b\\\" c\\\\d\"");
  EXPECT_EQ(json_string("line 1\nline 2\tx\r"), "\"line 1\\nline 2\\tx\\r\"");
  EXPECT_EQ(json_string(std::string("\x01\x1f", 2)), "\"\\u0001\\u001F\"");
  EXPECT_EQ(json_string("0x8130 \xC2\xB7 ok"), "\"0x8130 \xC2\xB7 ok\"");  // UTF-8 kept
}
