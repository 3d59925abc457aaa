#include "hil/runner/sweep_command.hpp"

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <spdlog/spdlog.h>

#include "drivers/process/child_process.hpp"
#include "hil/runner/run_command.hpp"
#include "hil/runner/sweep_plan.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

struct Slot {
  std::unique_ptr<ChildProcess> child;
  std::size_t cell = 0;
};

// The first error `hil run` logged (its "[hil] error " lines go to the
// cell's .log), without the prefix, with the lines that continue it (an
// error over several lines: "refuses scenario X:" then the reason); "" if
// none.
std::string first_error(const fs::path& log) {
  std::ifstream in(log);
  const std::string tag = "[hil] error ";
  std::string error;
  bool found = false;
  for (std::string line; std::getline(in, line);) {
    if (found) {
      if (line.empty() || line.front() == '[') break;  // the next log line
      error += " " + line;
    } else if (const auto p = line.find(tag); p != std::string::npos) {
      error = line.substr(p + tag.size());
      found = true;
    }
  }
  return error;
}

// A slot's cell has ended: its status, summary and error go into the plan.
void collect_cell(SweepPlan& plan, Slot& slot, int status, std::size_t done) {
  auto& c = plan.cells[slot.cell];
  c.status = status;
  std::ifstream in(plan.out / c.name / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  c.summary_json = ss.str();
  if (status != 0) c.error = first_error(plan.out / (c.name + ".log"));
  const bool expected = failure_expected(plan, c);
  spdlog::info("[{}/{}] {} {}", done, plan.cells.size(), c.name,
               status == 0 ? (expected ? "ran to the end, but it is expected to fail" : "ok")
                           : std::string(expected ? "failed as expected" : "FAILED") + " (" +
                                 ChildProcess::describe_status(status) + "): " + c.error + "; see " +
                                 (plan.out / (c.name + ".log")).string());
  slot.child.reset();
}

void start_cell(const SweepPlan& plan, const SweepOptions& opt, Slot& slot, std::size_t s, std::size_t cell) {
  const auto& c = plan.cells[cell];
  std::error_code ignored;  // an earlier sweep's summary must not stand for this run's
  fs::remove(plan.out / c.name / "summary.json", ignored);
  const std::string iface = opt.bus == "loopback" ? "" : plan.interfaces[s];
  slot.child = std::make_unique<ChildProcess>(c.name, cell_run_argv(plan, c, opt.hil_bin, opt.bus, iface),
                                              (plan.out / (c.name + ".log")).string(),
                                              (plan.out / (c.name + ".out")).string());
  slot.cell = cell;
}

// Runs every cell, `plan.jobs` at once; 0, or 130 when interrupted.
int run_cells(SweepPlan& plan, const SweepOptions& opt) {
  std::vector<Slot> slots(static_cast<std::size_t>(plan.jobs));
  std::size_t next = 0, done = 0;
  while (done < plan.cells.size()) {
    for (std::size_t s = 0; s < slots.size(); ++s) {
      auto& slot = slots[s];
      if (slot.child)
        if (auto st = slot.child->poll()) collect_cell(plan, slot, *st, ++done);
      if (!slot.child && next < plan.cells.size() && !stop_requested()) start_cell(plan, opt, slot, s, next++);
    }
    if (stop_requested()) {
      for (auto& slot : slots) if (slot.child) slot.child->signal(SIGINT);
      for (auto& slot : slots) if (slot.child) slot.child->terminate(std::chrono::milliseconds(8000));
      spdlog::warn("sweep interrupted after {} of {} cells", done, plan.cells.size());
      return 130;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

}  // namespace

int run_sweep(const SweepOptions& opt) {
  SweepPlan plan;
  try {
    if (opt.bus != "vcan" && opt.bus != "loopback")
      throw SweepError("--bus " + opt.bus + ": expected vcan or loopback");
    plan = load_sweep_plan(opt);
    fs::create_directories(plan.out);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (opt.bus == "loopback")
    spdlog::info("sweep {}: {} cells, {} at once, each in process over the loopback bus", opt.sweep_path,
                 plan.cells.size(), plan.jobs);
  else
    spdlog::info("sweep {}: {} cells, {} at once on {}", opt.sweep_path, plan.cells.size(), plan.jobs,
                 fmt::join(plan.interfaces.begin(), plan.interfaces.begin() + plan.jobs, ","));
  try {
    if (run_cells(plan, opt) != 0) return 130;
    const int failed = write_sweep_results(plan);
    spdlog::info("results: {} and {}", (plan.out / "results.csv").string(), (plan.out / "results.md").string());
    if (plan.tables == "pagilla")
      spdlog::info("paper comparison: {} and {}", (plan.out / "table1.md").string(), (plan.out / "table2.md").string());
    if (failed) spdlog::error("{} of {} cells failed", failed, plan.cells.size());
    return failed ? 1 : 0;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace hil::runner
