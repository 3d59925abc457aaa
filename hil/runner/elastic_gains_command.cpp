#include "hil/runner/elastic_gains_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "drivers/process/child_process.hpp"
#include "hil/controller/elastic_law_config.hpp"

namespace hil::runner {
namespace fs = std::filesystem;

namespace {

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

// tools/plot_gains.py CSV PNG; exit 3: no matplotlib (the CSV stays).
void plot(const GainsOptions& o, const fs::path& csv, const fs::path& png) {
  if (!o.plot) return;
  const auto script = fs::path(o.source_dir) / "tools" / "plot_gains.py";
  try {
    // The system Python, whose matplotlib tools/install-deps installs (as for tools/report.py).
    const auto r = hil::process::run({"/usr/bin/python3", script.string(), csv.string(), png.string()},
                                     std::chrono::seconds(120));
    if (r.status == 3)
      spdlog::warn("no PNG: /usr/bin/python3 has no matplotlib (tools/install-deps installs python3-matplotlib); {} is written",
                   csv.string());
    else if (r.status != 0 || r.timed_out)
      spdlog::warn("no PNG: {} failed ({}): {}", script.string(), r.timed_out ? "timed out" : "exit status",
                   r.output);
    else
      spdlog::info("wrote {}", png.string());
  } catch (const std::exception& e) {
    spdlog::warn("no PNG: {}", e.what());
  }
}

}  // namespace

int run_gains(const GainsOptions& options) {
  try {
    const auto cfg = hil::controller::load_elastic_cell_config(options.scenario_path);
    if (options.map) {
      const auto map = compute_gain_map(cfg, options.map_options);
      const fs::path out =
          options.out_dir.empty() ? fs::path("out") / fs::path(options.scenario_path).stem() : fs::path(options.out_dir);
      fs::create_directories(out);
      write_file(out / "gain_map.csv", gain_map_csv(map));
      spdlog::info("map {} x {}: {} of {} cells stable; wrote {}", map.options.x.key, map.options.y.key,
                   map.stable_cells, map.cells.size(), (out / "gain_map.csv").string());
      plot(options, out / "gain_map.csv", out / "gain_map.png");
    }
    const auto table = compute_gain_table(cfg);
    std::fputs(gain_table_text(cfg, table).c_str(), stdout);
    std::fflush(stdout);
    return table.report.stable ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}

}  // namespace hil::runner
