// A scripted wrench for ft-emu: CSV rows `t_s,fx_n,fy_n,fz_n,tx_nm,ty_nm,tz_nm`
// (sensor frame, SI), linearly interpolated in time; held constant before
// the first and after the last row. Lines starting with '#' and blank
// lines are skipped; the first other line may be a header (non-numeric).
#pragma once

#include <string>
#include <vector>

#include "drivers/ati/wrench.hpp"

namespace hil::ati {

class WrenchScript {
 public:
  struct Point {
    double t_s = 0.0;
    Wrench wrench;
  };

  /// Throws AtiConfigError naming the line and the problem (wrong column
  /// count, not a number, time not increasing, no rows). Not for the cycle.
  static WrenchScript parse(const std::string& csv_text, const std::string& source_name = "script");
  /// Reads the file; throws AtiConfigError if it cannot be opened or parsed.
  static WrenchScript load(const std::string& path);
  /// A script holding one wrench for all time.
  static WrenchScript constant(const Wrench& wrench);

  /// Wrench at time t_s (s). Allocation-free; may run in the cycle.
  Wrench at(double t_s) const;

  const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;
};

/// Parse "fx,fy,fz,tx,ty,tz" (N, N·m). Throws AtiConfigError naming the text.
Wrench parse_wrench(const std::string& text);

}  // namespace hil::ati
