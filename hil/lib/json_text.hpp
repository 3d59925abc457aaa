// The JSON text of summary values, written in one place for summary.json
// (hil/lib/metrics.cpp) and the summary of a failed run
// (hil/runner/incomplete_run.cpp).
//   json_number(x)   10 significant digits; NaN and ±inf as null (JSON has neither)
//   json_string(s)   "s" with ", \ and the control characters escaped (RFC 8259, 7)
#pragma once

#include <string>

namespace hil::runner {

/// `x` with 10 significant digits, or `null` if it is not finite. Never throws
/// but std::bad_alloc.
std::string json_number(double x);

/// `s` as a JSON string literal: quotes, backslashes and the characters
/// below 0x20 escaped (\n, \t, \r, others \u00XX); other bytes as given.
std::string json_string(const std::string& s);

}  // namespace hil::runner
