#include "hil/runner/paper_tables.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <stdexcept>

namespace hil::runner {
namespace {

struct Column { double speed; const char* rigidity; const char* label; };
constexpr Column kColumns[] = {{0.14, "normal", "v=0.14 normal"},
                               {0.07, "normal", "v=0.07 normal"},
                               {0.07, "high", "v=0.07 high"}};
constexpr double kZeta[] = {0.0, 0.0025, 0.005, 0.0075};

// Pagilla & Yu (2001), Tables 1-2: [zeta][column] = {direct, transition}; "" = not reported.
const char* kTable1[4][3][2] = {
    {{"62.3", "56.1"}, {"73.73", "56.4"}, {"67.1", "62.5"}},
    {{"101.5", "63.5"}, {"136.9", "52.4"}, {"270.6", "81.5"}},
    {{"293.8", "101.3"}, {"282.8", "67.9"}, {"639.5", "105.7"}},
    {{"", "104.0"}, {"", "65.5"}, {"", ""}}};
const char* kTable2[4][3][2] = {
    {{"0", "0"}, {"0", "0"}, {"0", "0"}},
    {{"2", "0"}, {"2-3", "0"}, {">=5", "1"}},
    {{"4-15", "1"}, {"4", "0"}, {">=5", "1"}},
    {{"", "1"}, {"", "0"}, {"", ""}}};

bool near(const std::string& s, double v) {
  if (s.empty()) return false;
  return std::abs(std::stod(s) - v) < 1e-9;
}

std::optional<std::string> find(const std::vector<CellResult>& cells, double zeta, const Column& col,
                                const std::string& law, const std::string& metric) {
  for (const auto& c : cells) {
    auto get = [&](const std::string& k) {
      auto it = c.settings.find(k);
      return it == c.settings.end() ? std::string() : it->second;
    };
    std::string rig = get("workpiece.rigidity");
    std::string l = get("controller.law");
    auto strip = [](std::string s) {
      if (s.size() >= 2 && s.front() == '"') s = s.substr(1, s.size() - 2);
      return s;
    };
    if (near(get("workpiece.zeta_m"), zeta) && near(get("trajectory.feed_speed_m_s"), col.speed) &&
        strip(rig) == col.rigidity && strip(l) == law) {
      if (!c.ok) return std::string("failed");
      auto it = c.metrics.find(metric);
      return it == c.metrics.end() ? std::string("?") : it->second;
    }
  }
  return std::nullopt;
}

// The paper's grid: the keys every Pagilla table cell is found by.
bool grid_key(const std::string& key) {
  return key == "workpiece.zeta_m" || key == "trajectory.feed_speed_m_s" || key == "workpiece.rigidity" ||
         key == "controller.law";
}

// "key = value" of every setting of the cells beyond the paper's grid (e.g. a
// one-valued axis controller.sgn_boundary_rad_s = [0.0]), each once.
std::string extra_settings(const std::vector<CellResult>& cells) {
  std::map<std::string, std::set<std::string>> seen;
  for (const auto& c : cells)
    for (const auto& [k, v] : c.settings)
      if (!grid_key(k)) seen[k].insert(v);
  std::string out;
  for (const auto& [k, values] : seen) {
    std::string list;
    for (const auto& v : values) list += (list.empty() ? "" : ", ") + v;
    out += (out.empty() ? "" : "; ") + ("`" + k + "` = " + list);
  }
  return out;
}

std::string fmt_value(const std::optional<std::string>& v, bool integer) {
  if (!v) return "not run";
  if (*v == "failed" || *v == "?" || v->empty()) return *v;
  char b[32];
  std::snprintf(b, sizeof b, integer ? "%.0f" : "%.1f", std::stod(*v));
  return b;
}

// One table of the paper: what our sensor-visible figure is, and the
// plant's truth shown after it for reference.
struct TableSpec {
  const char* file;
  const char* title;
  const char* (*paper)[3][2];
  const char* sensor_metric;  // compared with the paper
  const char* truth_metric;   // for reference
  const char* sensor_what;    // the sensor metric's definition, for the heading
  bool integer;
};

// Whether transition's `t` is lower than direct's `d` by more than a reading
// can differ for nothing: counts (bounces) by one at least, forces by more
// than 5 % (the paper's smallest gap is 7 %, 67.1 / 62.5 N; a run's sensor
// noise, 0.05 N, is 0.1 % of a 45 N reading).
bool is_clearly_lower(double t, double d, bool integer) { return integer ? t < d : t < 0.95 * d; }

// The grid of `metric`, ours (direct / transition) then the paper's; returns
// the cells with ζ >= 2.5 mm where transition control is not lower.
std::string write_grid(std::ofstream& md, const std::vector<CellResult>& cells, const TableSpec& spec,
                       const std::string& metric) {
  md << "| ζ [mm] |";
  for (const auto& c : kColumns) md << " " << c.label << " |";
  md << "\n|---|---|---|---|\n";
  std::string notes;
  for (int z = 0; z < 4; ++z) {
    char zs[16];
    std::snprintf(zs, sizeof zs, "%.1f", kZeta[z] * 1e3);
    md << "| " << zs << " |";
    for (int c = 0; c < 3; ++c) {
      const auto d = find(cells, kZeta[z], kColumns[c], "direct", metric);
      const auto t = find(cells, kZeta[z], kColumns[c], "transition", metric);
      auto paper = [&](int law) { return std::string(*spec.paper[z][c][law] ? spec.paper[z][c][law] : "–"); };
      md << " **" << fmt_value(d, spec.integer) << " / " << fmt_value(t, spec.integer) << "** (" << paper(0)
         << " / " << paper(1) << ") |";
      // Name the qualitative differences: the paper's claim is transition < direct for ζ >= 2.5 mm.
      if (d && t && *d != "failed" && *t != "failed" && *d != "?" && *t != "?" && !d->empty() && !t->empty() &&
          kZeta[z] >= 0.0025) {
        const double dv = std::stod(*d), tv = std::stod(*t);
        if (!is_clearly_lower(tv, dv, spec.integer) && !(spec.integer && dv == 0 && tv == 0))
          notes += std::string("- ζ = ") + zs + " mm, " + kColumns[c].label +
                   ": transition control does not lower " + metric + " here (" + fmt_value(d, spec.integer) +
                   " vs " + fmt_value(t, spec.integer) + (tv < dv ? ", less than 5 % apart" : "") +
                   "), unlike the paper.\n";
      }
    }
    md << "\n";
  }
  return notes;
}

void write_table(const std::vector<CellResult>& cells, const std::string& out_dir, const TableSpec& spec) {
  const std::string path = out_dir + "/" + spec.file;
  std::ofstream md(path);
  if (!md) throw std::runtime_error("cannot write " + path + ": is the sweep's output folder writable?");
  md << "# " << spec.title << ", as the sensor shows it\n\n"
     << "Each cell: **ours** direct switch / transition control, then (paper: direct / transition).\n"
     << "The paper's figures are sensor readings, so ours are what the F/T sensor shows: `" << spec.sensor_metric
     << "`, " << spec.sensor_what << ". The plant's ground truth (`" << spec.truth_metric
     << "`) follows for reference. Measured by `hil sweep`; the paper's are from Pagilla & Yu (2001). "
        "\"–\" means the paper reports no value.\n\n";
  if (const std::string extra = extra_settings(cells); !extra.empty())
    md << "Run with settings beyond the defaults: " << extra << ".\n\n";
  const std::string notes = write_grid(md, cells, spec, spec.sensor_metric);
  md << "\n## Differences from the paper (as the sensor shows them)\n\n"
     << (notes.empty() ? "- In every cell with ζ ≥ 2.5 mm transition control gives a lower value "
                         "than direct switching (forces by more than 5 %), as in the paper.\n"
                       : notes)
     << "- Absolute values differ: the plant's contact stiffness and restitution are calibrated once "
        "(docs/plant.md) against the direct-switch column, not fitted cell by cell.\n";
  md << "\n## Ground truth (plant), for reference\n\n";
  write_grid(md, cells, spec, spec.truth_metric);
}

}  // namespace

void write_pagilla_tables(const std::vector<CellResult>& cells, const std::string& out_dir) {
  write_table(cells, out_dir,
              {"table1.md", "Table 1: peak normal force [N]", kTable1, "peak_sensor_normal_force_n",
               "peak_normal_force_n",
               "the largest f_n in the sensor's own output stream (every 0.5 ms filtered output, as the "
               "paper sampled its force data: truth.csv's sensor_normal_force_n) from the first true contact "
               "to 1 s into the steady constrained phase",
               false});
  write_table(cells, out_dir,
              {"table2.md", "Table 2: bounces", kTable2, "bounces_sensor", "bounces",
               "contact losses in that 0.5 ms stream (contact above 2 N, lost below 0.5 N) until the end of "
               "the constrained phase",
               true});
}

}  // namespace hil::runner
