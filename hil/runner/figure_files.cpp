#include "hil/runner/figure_files.hpp"

#include <chrono>
#include <fstream>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "drivers/process/child_process.hpp"

namespace hil::runner {

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + path.string());
}

void plot_csv(const std::filesystem::path& script, const std::vector<std::string>& args,
              const std::filesystem::path& csv, const std::filesystem::path& png) noexcept {
  try {
    std::vector<std::string> argv{"/usr/bin/python3", script.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.push_back(csv.string());
    argv.push_back(png.string());
    const auto r = hil::process::run(argv, std::chrono::seconds(120));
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

}  // namespace hil::runner
