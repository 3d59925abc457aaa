#include "hil/runner/sweep_command.hpp"

#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <spdlog/spdlog.h>
#include <toml++/toml.h>

#include "drivers/config/toml_file.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/runner/paper_tables.hpp"
#include "hil/runner/run_command.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

struct Axis {
  std::string key;
  std::vector<std::string> values;  // TOML syntax
};

struct Cell {
  std::vector<std::pair<std::string, std::string>> settings;
  std::string name;
  int status = -1;
  std::string summary_json;
};

std::string toml_value(const toml::node& n) {
  std::ostringstream o;
  if (auto s = n.value<std::string>()) o << '"' << *s << '"';
  else if (auto d = n.value<double>()) { o.precision(12); o << *d; if (n.is_integer()) o.str(std::to_string(*n.value<long long>())); }
  else if (auto b = n.value<bool>()) o << (*b ? "true" : "false");
  else throw std::runtime_error("grid values must be strings, numbers or booleans");
  return o.str();
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o.push_back(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_');
  return o;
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

}  // namespace

int run_sweep(const SweepOptions& opt) {
  toml::table t;
  try {
    t = hil::config::load_toml<std::runtime_error>(opt.sweep_path);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const auto* sweep = t["sweep"].as_table();
  const auto* grid = t["grid"].as_table();
  if (!sweep || !grid) {
    spdlog::error("{}: a sweep file needs [sweep] (base, out, jobs, interfaces) and [grid]",
                  opt.sweep_path);
    return 2;
  }
  for (const auto& [k, v] : *sweep) {
    static const std::set<std::string> known = {"base", "out", "jobs", "interfaces", "tables",
                                                "name", "set"};
    if (!known.count(std::string(k.str()))) {
      spdlog::error("{}: unknown key sweep.{} (known: base, out, jobs, interfaces, tables, set)",
                    opt.sweep_path, k.str());
      return 2;
    }
  }
  const fs::path dir = fs::path(opt.sweep_path).parent_path();
  const auto base_rel = (*sweep)["base"].value<std::string>();
  if (!base_rel) {
    spdlog::error("{}: sweep.base (the scenario file to vary) is missing", opt.sweep_path);
    return 2;
  }
  const std::string base = (dir / *base_rel).string();
  const fs::path out = !opt.out_dir.empty() ? fs::path(opt.out_dir)
                                            : fs::path((*sweep)["out"].value_or<std::string>("out/sweep"));
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>((*sweep)["jobs"].value_or<long long>(2));
  std::vector<std::string> ifaces;
  if (const auto* arr = (*sweep)["interfaces"].as_array())
    for (const auto& n : *arr) ifaces.push_back(n.value_or<std::string>(""));
  if (ifaces.empty()) ifaces = {"vcan0", "vcan1", "vcan2", "vcan3"};
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(ifaces.size())));
  std::vector<std::string> fixed;
  if (const auto* s = (*sweep)["set"].as_table())
    for (const auto& [k, v] : *s) fixed.push_back(std::string(k.str()) + "=" + toml_value(v));

  std::vector<Axis> axes;
  try {
    for (const auto& [k, v] : *grid) {
      Axis a{std::string(k.str()), {}};
      const auto* arr = v.as_array();
      if (!arr || arr->empty())
        throw std::runtime_error("grid.\"" + a.key + "\" must be a non-empty array of values");
      for (const auto& n : *arr) a.values.push_back(toml_value(n));
      axes.push_back(std::move(a));
    }
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", opt.sweep_path, e.what());
    return 2;
  }
  std::vector<Cell> cells(1);
  for (const auto& a : axes) {
    std::vector<Cell> next;
    for (const auto& c : cells)
      for (const auto& v : a.values) {
        Cell n = c;
        n.settings.emplace_back(a.key, v);
        n.name += (n.name.empty() ? "" : "__") + slug(a.key.substr(a.key.find('.') + 1)) + "-" + slug(v);
        next.push_back(std::move(n));
      }
    cells = std::move(next);
  }
  fs::create_directories(out);
  spdlog::info("sweep {}: {} cells, {} at once on {}", opt.sweep_path, cells.size(), jobs,
               fmt::join(std::vector<std::string>(ifaces.begin(), ifaces.begin() + jobs), ","));

  struct Slot { std::unique_ptr<ChildProcess> child; std::size_t cell = 0; };
  std::vector<Slot> slots(static_cast<std::size_t>(jobs));
  std::size_t next = 0, done = 0;
  while (done < cells.size()) {
    for (std::size_t s = 0; s < slots.size(); ++s) {
      auto& slot = slots[s];
      if (slot.child) {
        if (auto st = slot.child->poll()) {
          auto& c = cells[slot.cell];
          c.status = *st;
          std::ifstream in(out / c.name / "summary.json");
          std::stringstream ss;
          ss << in.rdbuf();
          c.summary_json = ss.str();
          ++done;
          spdlog::info("[{}/{}] {} {}", done, cells.size(), c.name,
                       *st == 0 ? "ok" : "FAILED (" + ChildProcess::describe_status(*st) + "), see " +
                                              (out / (c.name + ".log")).string());
          slot.child.reset();
        }
      }
      if (!slot.child && next < cells.size() && !stop_requested()) {
        auto& c = cells[next];
        std::vector<std::string> argv = {opt.hil_bin, "run", base, "--can", ifaces[s],
                                         "--out", (out / c.name).string(), "--no-progress"};
        for (const auto& f : fixed) { argv.push_back("--set"); argv.push_back(f); }
        for (const auto& [k, v] : c.settings) { argv.push_back("--set"); argv.push_back(k + "=" + v); }
        slot.child = std::make_unique<ChildProcess>(c.name, argv, (out / (c.name + ".log")).string(),
                                                    (out / (c.name + ".out")).string());
        slot.cell = next++;
      }
    }
    if (stop_requested()) {
      for (auto& slot : slots) if (slot.child) slot.child->signal(SIGINT);
      for (auto& slot : slots) if (slot.child) slot.child->terminate(std::chrono::milliseconds(8000));
      spdlog::warn("sweep interrupted after {} of {} cells", done, cells.size());
      return 130;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  // One results table.
  const std::vector<std::string> metrics = {"peak_normal_force_n", "bounces", "force_mean_n",
                                            "force_rms_error_n", "xi_estimate", "removed_volume_m3",
                                            "cycles", "overruns", "wall_s"};
  std::ofstream csv(out / "results.csv"), md(out / "results.md");
  for (const auto& a : axes) csv << a.key << ",";
  csv << "status";
  md << "| ";
  for (const auto& a : axes) md << a.key << " | ";
  md << "status |";
  for (const auto& m : metrics) { csv << "," << m; md << " " << m << " |"; }
  csv << "\n";
  md << "\n|";
  for (std::size_t i = 0; i < axes.size() + 1 + metrics.size(); ++i) md << "---|";
  md << "\n";
  int failed = 0;
  std::vector<CellResult> results;
  for (const auto& c : cells) {
    md << "| ";
    CellResult r;
    for (const auto& [k, v] : c.settings) {
      csv << v << ",";
      md << v << " | ";
      r.settings[k] = v;
    }
    csv << (c.status == 0 ? "ok" : "failed");
    md << (c.status == 0 ? "ok" : "**failed**") << " |";
    for (const auto& m : metrics) {
      const auto v = json_field(c.summary_json, m);
      csv << "," << v;
      md << " " << v << " |";
      r.metrics[m] = v;
    }
    r.ok = c.status == 0;
    csv << "\n";
    md << "\n";
    failed += c.status != 0;
    results.push_back(std::move(r));
  }
  spdlog::info("results: {} and {}", (out / "results.csv").string(), (out / "results.md").string());
  if ((*sweep)["tables"].value_or<std::string>("") == "pagilla") {
    write_pagilla_tables(results, out.string());
    spdlog::info("paper comparison: {} and {}", (out / "table1.md").string(), (out / "table2.md").string());
  }
  if (failed) spdlog::error("{} of {} cells failed", failed, cells.size());
  return failed ? 1 : 0;
}

}  // namespace hil::runner
