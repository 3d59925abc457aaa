// The steps of `hil sweep` that need no bus: the sweep file read into a
// plan (base scenario, grid, cells), each cell's `hil run` command line,
// and the results table from the cells' summaries.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hil/runner/sweep_command.hpp"

namespace hil::runner {

class SweepError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SweepAxis {
  std::string key;                  ///< "section.key"
  std::vector<std::string> values;  ///< TOML syntax
};

struct SweepCell {
  std::vector<std::pair<std::string, std::string>> settings;  ///< {key, TOML value}, one per axis
  std::string name;                 ///< folder name: "zeta_m-0.001__rigidity-_high_"
  int status = -1;                  ///< exit status of its `hil run` (-1: not run)
  std::string summary_json;         ///< its summary.json ("" if none)
};

struct SweepPlan {
  std::string base;                  ///< scenario file every cell varies
  std::filesystem::path out;         ///< output folder
  int jobs = 1;                      ///< cells at once
  std::vector<std::string> interfaces;  ///< vcan: cell slot s runs on interfaces[s]
  std::vector<std::string> fixed;    ///< sweep.set overrides, "section.key=value"
  std::vector<SweepAxis> axes;
  std::vector<SweepCell> cells;      ///< the grid's cartesian product
  std::string tables;                ///< sweep.tables ("pagilla" or "")
};

/// Reads the sweep file and builds the plan; options' out_dir, jobs and bus
/// take precedence over the file (over loopback, jobs is not limited by the
/// interfaces). Throws SweepError naming the file and what is wrong.
SweepPlan load_sweep_plan(const SweepOptions& options);

/// The cells of `axes` (every combination, first axis slowest), named.
std::vector<SweepCell> expand_grid(const std::vector<SweepAxis>& axes);

/// argv of the `hil run` for `cell` on `interface` (vcan) or, with `bus`
/// "loopback", on the in-process bus (interface ignored).
std::vector<std::string> cell_run_argv(const SweepPlan& plan, const SweepCell& cell, const std::string& hil_bin,
                                       const std::string& bus, const std::string& interface);

/// Writes out/results.csv and results.md (and table1/2.md for the Pagilla
/// grid) from the cells' statuses and summaries; returns how many failed.
/// Throws std::runtime_error when a file cannot be written.
int write_sweep_results(const SweepPlan& plan);

/// The value of `key` in a summary.json text, as written ("" if absent).
std::string json_field(const std::string& json, const std::string& key);

}  // namespace hil::runner
