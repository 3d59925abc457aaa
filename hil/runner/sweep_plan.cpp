#include "hil/runner/sweep_plan.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "hil/runner/paper_tables.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

std::string toml_value(const toml::node& n) {
  std::ostringstream o;
  if (auto s = n.value<std::string>()) o << '"' << *s << '"';
  else if (n.is_integer()) o << *n.value<long long>();
  else if (auto d = n.value<double>()) { o.precision(12); o << *d; }
  else if (auto b = n.value<bool>()) o << (*b ? "true" : "false");
  else throw std::runtime_error("grid values must be strings, numbers or booleans");
  return o.str();
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_');
  return o;
}

const toml::table& section(const toml::table& t, const char* name, const std::string& path) {
  const auto* s = t[name].as_table();
  if (!s) throw SweepError(path + ": a sweep file needs [sweep] (base, out, jobs, interfaces) and [grid]");
  return *s;
}

void check_sweep_keys(const toml::table& sweep, const std::string& path) {
  static const std::set<std::string> known = {"base", "out", "jobs", "interfaces", "tables", "name", "set"};
  for (const auto& [k, v] : sweep)
    if (!known.count(std::string(k.str())))
      throw SweepError(path + ": unknown key sweep." + std::string(k.str()) +
                       " (known: base, out, jobs, interfaces, tables, set)");
}

std::vector<SweepAxis> read_axes(const toml::table& grid, const std::string& path) {
  std::vector<SweepAxis> axes;
  try {
    for (const auto& [k, v] : grid) {
      SweepAxis a{std::string(k.str()), {}};
      const auto* arr = v.as_array();
      if (!arr || arr->empty()) throw std::runtime_error("grid.\"" + a.key + "\" must be a non-empty array of values");
      for (const auto& n : *arr) a.values.push_back(toml_value(n));
      axes.push_back(std::move(a));
    }
  } catch (const std::exception& e) {
    throw SweepError(path + ": " + e.what());
  }
  return axes;
}

}  // namespace

std::vector<SweepCell> expand_grid(const std::vector<SweepAxis>& axes) {
  std::vector<SweepCell> cells(1);
  for (const auto& a : axes) {
    std::vector<SweepCell> next;
    for (const auto& c : cells)
      for (const auto& v : a.values) {
        SweepCell n = c;
        n.settings.emplace_back(a.key, v);
        n.name += (n.name.empty() ? "" : "__") + slug(a.key.substr(a.key.find('.') + 1)) + "-" + slug(v);
        next.push_back(std::move(n));
      }
    cells = std::move(next);
  }
  return cells;
}

SweepPlan load_sweep_plan(const SweepOptions& opt) {
  toml::table t;
  try {
    t = toml::parse_file(opt.sweep_path);
  } catch (const toml::parse_error& e) {
    throw SweepError(opt.sweep_path + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
  const auto& sweep = section(t, "sweep", opt.sweep_path);
  const auto& grid = section(t, "grid", opt.sweep_path);
  check_sweep_keys(sweep, opt.sweep_path);
  const auto base_rel = sweep["base"].value<std::string>();
  if (!base_rel) throw SweepError(opt.sweep_path + ": sweep.base (the scenario file to vary) is missing");
  SweepPlan plan;
  plan.base = (fs::path(opt.sweep_path).parent_path() / *base_rel).string();
  plan.out = !opt.out_dir.empty() ? fs::path(opt.out_dir) : fs::path(sweep["out"].value_or<std::string>("out/sweep"));
  plan.jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(sweep["jobs"].value_or<long long>(2));
  if (const auto* arr = sweep["interfaces"].as_array())
    for (const auto& n : *arr) plan.interfaces.push_back(n.value_or<std::string>(""));
  if (plan.interfaces.empty()) plan.interfaces = {"vcan0", "vcan1", "vcan2", "vcan3"};
  const int slots = opt.bus == "loopback" ? plan.jobs : static_cast<int>(plan.interfaces.size());
  plan.jobs = std::max(1, std::min(plan.jobs, slots));
  if (const auto* s = sweep["set"].as_table())
    for (const auto& [k, v] : *s) plan.fixed.push_back(std::string(k.str()) + "=" + toml_value(v));
  plan.axes = read_axes(grid, opt.sweep_path);
  plan.cells = expand_grid(plan.axes);
  plan.tables = sweep["tables"].value_or<std::string>("");
  return plan;
}

std::vector<std::string> cell_run_argv(const SweepPlan& plan, const SweepCell& cell, const std::string& hil_bin,
                                       const std::string& bus, const std::string& interface) {
  std::vector<std::string> argv = {hil_bin, "run", plan.base};
  if (bus == "loopback") {
    argv.insert(argv.end(), {"--bus", "loopback"});
  } else {
    argv.insert(argv.end(), {"--can", interface});
  }
  argv.insert(argv.end(), {"--out", (plan.out / cell.name).string(), "--no-progress"});
  for (const auto& f : plan.fixed) argv.insert(argv.end(), {"--set", f});
  for (const auto& [k, v] : cell.settings) argv.insert(argv.end(), {"--set", k + "=" + v});
  return argv;
}

std::string json_field(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\":");
  if (p == std::string::npos) return "";
  auto a = p + key.size() + 3;
  while (a < json.size() && json[a] == ' ') ++a;
  auto b = a;
  int depth = 0;
  while (b < json.size() && !(depth == 0 && (json[b] == ',' || json[b] == '\n'))) {
    if (json[b] == '[' || json[b] == '{') ++depth;
    if (json[b] == ']' || json[b] == '}') --depth;
    ++b;
  }
  return json.substr(a, b - a);
}

namespace {
const std::vector<std::string> kMetrics = {"peak_normal_force_n", "bounces", "force_mean_n",
                                           "force_rms_error_n", "xi_estimate", "removed_volume_m3",
                                           "cycles", "overruns", "wall_s"};

void write_headers(const SweepPlan& plan, std::ostream& csv, std::ostream& md) {
  for (const auto& a : plan.axes) csv << a.key << ",";
  csv << "status";
  md << "| ";
  for (const auto& a : plan.axes) md << a.key << " | ";
  md << "status |";
  for (const auto& m : kMetrics) { csv << "," << m; md << " " << m << " |"; }
  csv << "\n";
  md << "\n|";
  for (std::size_t i = 0; i < plan.axes.size() + 1 + kMetrics.size(); ++i) md << "---|";
  md << "\n";
}

CellResult write_row(const SweepCell& c, std::ostream& csv, std::ostream& md) {
  md << "| ";
  CellResult r;
  for (const auto& [k, v] : c.settings) {
    csv << v << ",";
    md << v << " | ";
    r.settings[k] = v;
  }
  csv << (c.status == 0 ? "ok" : "failed");
  md << (c.status == 0 ? "ok" : "**failed**") << " |";
  for (const auto& m : kMetrics) {
    const auto v = json_field(c.summary_json, m);
    csv << "," << v;
    md << " " << v << " |";
    r.metrics[m] = v;
  }
  r.ok = c.status == 0;
  csv << "\n";
  md << "\n";
  return r;
}
}  // namespace

int write_sweep_results(const SweepPlan& plan) {
  std::ofstream csv(plan.out / "results.csv"), md(plan.out / "results.md");
  if (!csv || !md) throw std::runtime_error("cannot write the results in " + plan.out.string());
  write_headers(plan, csv, md);
  int failed = 0;
  std::vector<CellResult> results;
  for (const auto& c : plan.cells) {
    results.push_back(write_row(c, csv, md));
    failed += c.status != 0;
  }
  if (plan.tables == "pagilla") write_pagilla_tables(results, plan.out.string());
  return failed;
}

}  // namespace hil::runner
