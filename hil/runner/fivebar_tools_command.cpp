#include "hil/runner/fivebar_tools_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <spdlog/spdlog.h>

#include "hil/controller/controller_config.hpp"
#include "hil/runner/figure_files.hpp"

namespace hil::runner {
namespace fs = std::filesystem;

namespace {
hil::control::FivebarLawConfig load_fivebar(const std::string& path) {
  auto cfg = hil::controller::load_controller_config(path);
  if (cfg.robot_model != "fivebar")
    throw std::runtime_error(path + ": robot.model is \"" + cfg.robot_model + "\", these figures need \"fivebar\"");
  return cfg.fivebar;
}

fs::path out_dir(const FivebarToolOptions& o) {
  fs::path out = o.out_dir.empty() ? fs::path("out") / fs::path(o.scenario_path).stem() : fs::path(o.out_dir);
  fs::create_directories(out);
  return out;
}

// tools/plot_fivebar.py KIND CSV PNG; exit 3: no matplotlib.
void plot(const FivebarToolOptions& o, const std::string& kind, const fs::path& csv, const fs::path& png) {
  if (o.plot) plot_csv(fs::path(o.source_dir) / "tools" / "plot_fivebar.py", {kind}, csv, png);
}
}  // namespace

int run_lift_band(const FivebarToolOptions& options, const LiftBandOptions& lift) {
  try {
    const auto cfg = load_fivebar(options.scenario_path);
    const auto band = compute_lift_band(cfg, lift);
    const auto out = out_dir(options);
    write_text_file(out / "lift_band.csv", lift_band_csv(band));
    spdlog::info("path ({:.3f}, {:.3f}) -> ({:.3f}, {:.3f}) m, t_f {:.2f} s, cruise {:.4f} m/s, f_d {:.2f} N, "
                 "limits {:.2f} / {:.2f} N·m; wrote {}",
                 cfg.path_start_m(0), cfg.path_start_m(1), cfg.path_end_m(0), cfg.path_end_m(1), band.t_f_s,
                 band.cruise_speed_m_s, cfg.f_d_n, cfg.torque_limit_nm(0), cfg.torque_limit_nm(1),
                 (out / "lift_band.csv").string());
    plot(options, "lift-band", out / "lift_band.csv", out / "lift_band.png");
    std::printf("%s\n", lift_band_line(band, lift).c_str());
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}

int run_workspace(const FivebarToolOptions& options, const WorkspaceOptions& workspace) {
  try {
    const auto cfg = load_fivebar(options.scenario_path);
    const auto ws = compute_workspace(cfg, workspace);
    const auto out = out_dir(options);
    write_text_file(out / "workspace.csv", workspace_csv(ws));
    std::size_t holds = 0;
    std::vector<std::size_t> holds_f(workspace.forces_n.size(), 0);
    for (const auto& p : ws.points) {
      holds += p.holds;
      for (std::size_t k = 0; k < holds_f.size(); ++k) holds_f[k] += p.holds_force[k];
    }
    std::printf("workspace: %zu grid points, %zu held at F_b = %.2f N", ws.points.size(), holds, workspace.lift_n);
    for (std::size_t k = 0; k < holds_f.size(); ++k)
      std::printf(", %zu hold %g N along the normal", holds_f[k], workspace.forces_n[k]);
    std::printf("\n");
    std::fflush(stdout);
    plot(options, "workspace", out / "workspace.csv", out / "workspace.png");
    return 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
}

}  // namespace hil::runner
