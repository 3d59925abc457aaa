#include "hil/runner/elastic_gains_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "hil/runner/figure_files.hpp"
#include "hil/controller/elastic_law_config.hpp"

namespace hil::runner {
namespace fs = std::filesystem;

namespace {

// tools/plot_gains.py CSV PNG; exit 3: no matplotlib (the CSV stays).
void plot(const GainsOptions& o, const fs::path& csv, const fs::path& png) {
  if (o.plot) plot_csv(fs::path(o.source_dir) / "tools" / "plot_gains.py", {}, csv, png);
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
      write_text_file(out / "gain_map.csv", gain_map_csv(map));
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
