// CsvRow: builds one CSV line in a fixed buffer with std::to_chars, for the
// writer threads of the cyclic logs. Same text as printf's "%.Ng" / "%.Nf"
// (to_chars with a precision is specified as printf in the "C" locale) at
// about a third of the cost, and no locale, no allocation.
#pragma once

#include <charconv>
#include <cstddef>
#include <cstring>
#include <string_view>

namespace hil::rt {

class CsvRow {
 public:
  /// %.<digits>g
  CsvRow& g(double v, int digits) { return put(v, std::chars_format::general, digits); }
  /// %.<decimals>f
  CsvRow& f(double v, int decimals) { return put(v, std::chars_format::fixed, decimals); }
  CsvRow& i(long long v) {
    sep();
    const auto r = std::to_chars(pos_, end_ - 1, v);
    if (r.ec == std::errc()) pos_ = r.ptr; else overflow_ = true;
    return *this;
  }
  CsvRow& s(std::string_view text) {
    sep();
    if (static_cast<std::size_t>(end_ - 1 - pos_) < text.size()) {
      overflow_ = true;
      return *this;
    }
    std::memcpy(pos_, text.data(), text.size());
    pos_ += text.size();
    return *this;
  }
  /// The line so far, without a newline.
  std::string_view view() const noexcept { return {buf_, static_cast<std::size_t>(pos_ - buf_)}; }
  /// True if a field did not fit (the line is then cut short).
  bool overflow() const noexcept { return overflow_; }

 private:
  CsvRow& put(double v, std::chars_format fmt, int precision) {
    sep();
    const auto r = std::to_chars(pos_, end_ - 1, v, fmt, precision);
    if (r.ec == std::errc()) pos_ = r.ptr; else overflow_ = true;
    return *this;
  }
  void sep() {
    if (first_) {
      first_ = false;
    } else if (pos_ < end_ - 1) {
      *pos_++ = ',';
    } else {
      overflow_ = true;
    }
  }

  char buf_[1024];
  char* pos_ = buf_;
  char* end_ = buf_ + sizeof buf_;
  bool first_ = true;
  bool overflow_ = false;
};

}  // namespace hil::rt
