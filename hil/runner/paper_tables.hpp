// Pagilla & Yu (2001) Tables 1 (peak normal force) and 2 (bounces), with
// our measured values beside the paper's, cell by cell.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace hil::runner {

struct CellResult {
  std::map<std::string, std::string> settings;  ///< "workpiece.zeta_m" -> "0.0025"
  std::map<std::string, std::string> metrics;   ///< "peak_normal_force_n" -> "101.2"
  bool ok = false;
};

/// Writes OUT/table1.md and OUT/table2.md. Grid keys used:
/// workpiece.zeta_m, trajectory.feed_speed_m_s, workpiece.rigidity,
/// controller.law ("direct" | "transition"); any other setting of the cells
/// is named in the heading. Each table compares the sensor-visible figure
/// (peak_sensor_normal_force_n, bounces_sensor: the paper's are sensor
/// readings) with the paper and says so, then shows the plant's truth
/// (peak_normal_force_n, bounces). Each cell with ζ >= 2.5 mm where
/// transition control is not clearly lower (a force by more than 5 %, a
/// count by one) is named as a difference from the paper. A metric not in a
/// cell shows "?".
/// Throws std::runtime_error naming a file that cannot be written.
void write_pagilla_tables(const std::vector<CellResult>& cells, const std::string& out_dir);

}  // namespace hil::runner
