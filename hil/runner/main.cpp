// build/bin/hil: run HIL scenarios (plant + controller over CAN) and sweeps.
#include <signal.h>
#include <unistd.h>

#include <filesystem>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "hil/runner/elastic_gains_command.hpp"
#include "hil/runner/faults_command.hpp"
#include "hil/runner/fivebar_tools_command.hpp"
#include "hil/runner/run_command.hpp"
#include "hil/runner/sweep_command.hpp"

namespace {
void on_signal(int signal_number) { hil::runner::request_stop(signal_number); }

std::filesystem::path self_dir() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::current_path() : p.parent_path();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"HIL runner for robotic surface finishing: starts the plant (emulated drives and "
               "F/T sensor) and the controller as separate processes on one CAN interface (or, with "
               "--bus loopback, runs both stacks in this process over the in-process bus), "
               "records the bus, computes the metrics and writes a report."};
  app.require_subcommand(1);
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();

  hil::runner::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "Run one scenario and write DIR/summary.json, plots and index.html");
  run_cmd->add_option("scenario", run.scenario_path, "Scenario file (TOML), e.g. hil/scenarios/finishing_mode2.toml")
      ->required()->check(CLI::ExistingFile);
  run_cmd->add_option("--bus", run.bus, "vcan: plant and controller as processes on the --can interface (the "
                      "reference); loopback: both stacks in this process, each in its own thread, over the "
                      "in-process bus (every frame encoded; no kernel CAN needed; same outputs)")
      ->check(CLI::IsMember({"vcan", "loopback"}))->capture_default_str();
  run_cmd->add_option("--can", run.interface, "CAN interface both processes use with --bus vcan (vcan0, can0)")
      ->capture_default_str();
  run_cmd->add_option("--pacing", run.pacing, "Override [pacing] mode: lockstep (SYNC as soon as the torques are out; "
                      "deterministic) or realtime (SYNC every period on the monotonic clock)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  run_cmd->add_option("--out", run.out_dir, "Output folder (default out/<scenario name>)");
  run_cmd->add_option("--set", run.overrides, "Override a scenario value, section.key=value in TOML syntax "
                      "(e.g. --set workpiece.zeta_m=0.0025 --set 'workpiece.rigidity=\"high\"'); repeatable");
  run_cmd->add_flag("--force", run.force, "Run even if the elastic2link cell's gains violate the preconditions "
                    "of Barasuol et al. (Eq. 37-38; see `hil gains`): the run then shows what goes wrong");
  bool no_report = false, no_progress = false;
  run_cmd->add_flag("--no-report", no_report, "Do not make plots and index.html");
  run_cmd->add_flag("--no-progress", no_progress, "Do not show task time and phase while running");

  hil::runner::SweepOptions sweep;
  auto* sweep_cmd = app.add_subcommand("sweep", "Run a grid of scenario variants and write results.md "
                                       "(and table1.md/table2.md for the Pagilla & Yu grid)");
  sweep_cmd->add_option("sweep", sweep.sweep_path, "Sweep file (TOML: [sweep] base/out/jobs/interfaces, [grid])")
      ->required()->check(CLI::ExistingFile);
  sweep_cmd->add_option("--out", sweep.out_dir, "Output folder (default: the sweep file's sweep.out)");
  sweep_cmd->add_option("-j,--jobs", sweep.jobs, "Runs at once, each on its own interface with --bus vcan, each "
                        "its own process with --bus loopback (default: sweep.jobs)");
  sweep_cmd->add_option("--bus", sweep.bus, "vcan: each cell on one of sweep.interfaces; loopback: each cell "
                        "as `hil run --bus loopback` (no interfaces needed)")
      ->check(CLI::IsMember({"vcan", "loopback"}))->capture_default_str();
  sweep_cmd->add_option("--scheduler", sweep.scheduler, "Run the cells on the Dask distributed cluster whose "
                        "scheduler is at tcp://HOST:PORT (each cell one `hil run --bus loopback` on a worker; "
                        "the workers must share this machine's filesystem, docs/sweeps.md); default: a local "
                        "pool of -j processes, no server. Implies --bus loopback")
      ->check([](const std::string& s) -> std::string {
        return s.rfind("tcp://", 0) == 0 && s.find(':', 6) != std::string::npos
                   ? ""
                   : "expected tcp://HOST:PORT (the address `dask scheduler` prints), e.g. tcp://127.0.0.1:8786";
      });
  sweep_cmd->add_flag("--fresh", sweep.fresh, "Run every cell again; by default a cell whose folder holds a "
                      "complete summary.json of the same settings and scenario is kept (the sweep resumes)");
  bool sweep_no_report = false;
  sweep_cmd->add_flag("--no-report", sweep_no_report, "Do not write index.html, neither the sweep's "
                      "(tools/report.py --sweep) nor the cells' (each cell's `hil run` gets --no-report; faster)");

  // Fault-injection campaigns (docs/safety.md): in process, lockstep.
  hil::runner::FaultsOptions faults;
  std::uint64_t faults_trial_seed = 0;
  auto* faults_cmd = app.add_subcommand("faults", "Fault-injection campaign: N trials of each fault kind at a random "
                                        "SYNC of the task, in process over the loopback bus (lockstep), or with --bus "
                                        "vcan a signal to the controller or plant process (realtime); writes "
                                        "DIR/faults.csv (every trial, its seed and replay command) and DIR/faults.md "
                                        "(per kind: stopped, rode through, UNSAFE, torque-off times). Exit 0 when every "
                                        "trial was safe, 1 otherwise, 2 on bad input");
  faults_cmd->add_option("scenario", faults.scenario_path, "Scenario file (TOML), e.g. tests/hil/short_following.toml")
      ->required()->check(CLI::ExistingFile);
  faults_cmd->add_option("--trials", faults.trials, "Trials per fault kind")->capture_default_str();
  faults_cmd->add_option("--kinds", faults.kinds, "Fault kinds, comma-separated or repeated (default: every kind of "
                         "the --bus). In process (--bus loopback): drop, delay, corrupt, sensor_overload, drive_emcy, "
                         "second_master, error_passive, bus_off. Processes (--bus vcan): controller_kill (SIGKILL), "
                         "controller_stop (SIGSTOP 20-1000 ms, then SIGCONT), plant_kill (SIGKILL)")
      ->delimiter(',');
  faults_cmd->add_option("--bus", faults.bus, "loopback: the in-process kinds, both stacks in this process (lockstep); "
                         "vcan: the process kinds, plant and controller as processes on --can (realtime pacing "
                         "unless --pacing lockstep)")
      ->check(CLI::IsMember({"loopback", "vcan"}))->capture_default_str();
  faults_cmd->add_option("--pacing", faults.pacing, "With --bus vcan: realtime (the default: SYNC on the controller's "
                         "clock, the plant keeps time after a controller death) or lockstep")
      ->check(CLI::IsMember({"realtime", "lockstep"}));
  faults_cmd->add_option("--can", faults.interface, "CAN interface of plant and controller with --bus vcan")
      ->capture_default_str();
  faults_cmd->add_option("--seed", faults.seed, "Campaign seed; each trial's seed follows from it, its kind and its "
                         "index")->capture_default_str();
  auto* replay_opt = faults_cmd->add_option("--trial-seed", faults_trial_seed, "Replay: run one trial of each --kinds "
                                            "with exactly this seed (printed for every trial and in faults.csv)");
  faults_cmd->add_option("--out", faults.out_dir, "Output folder (default out/faults_<scenario name>)");
  faults_cmd->add_option("--set", faults.overrides, "Override a scenario value, section.key=value (as hil run --set); "
                         "repeatable");
  faults_cmd->add_option("--force-limit-n", faults.force_limit_n, "A trial whose contact force after the fault exceeds "
                         "this [N] is UNSAFE whatever the controller did (0: no limit, forces only reported)")
      ->capture_default_str();
  faults_cmd->add_flag("--keep", faults.keep, "Keep every trial's folder (logs, truth); default: only the UNSAFE ones");

  // Five-bar model figures (Uddin & Nasu Fig. 7 and Fig. 5): no bus.
  hil::runner::FivebarToolOptions fb_tool;
  hil::runner::LiftBandOptions lift;
  bool no_plot = false;
  auto* lift_cmd = app.add_subcommand("lift-band", "Five-bar: peak |torque| of each motor along the task path per "
                                      "balancer lift F_b, from the controller's model (Uddin & Nasu Fig. 7); writes "
                                      "DIR/lift_band.csv (+ .png), last line `lift band: A..B N`");
  lift_cmd->add_option("scenario", fb_tool.scenario_path, "Five-bar scenario file (TOML)")
      ->required()->check(CLI::ExistingFile);
  lift_cmd->add_option("--out", fb_tool.out_dir, "Output folder (default out/<scenario file stem>)");
  lift_cmd->add_option("--speed-m-s", lift.speed_m_s, "Cruise speed along the path [m/s] (default: the "
                       "scenario's t_f, t_b; the paper's simulation: 0.01)");
  lift_cmd->add_option("--lift-min-n", lift.lift_min_n, "First F_b [N]")->capture_default_str();
  lift_cmd->add_option("--lift-max-n", lift.lift_max_n, "Last F_b [N]")->capture_default_str();
  lift_cmd->add_option("--lift-step-n", lift.lift_step_n, "F_b step [N]")->capture_default_str();
  lift_cmd->add_flag("--no-plot", no_plot, "Do not make the PNG");

  hil::runner::WorkspaceOptions ws;
  auto* ws_cmd = app.add_subcommand("workspace", "Five-bar: the Cartesian workspace over the (q1, q2) grid held "
                                    "at F_b, and where forces along the wall normal can be held within the "
                                    "torque limits (Uddin & Nasu Fig. 5); writes DIR/workspace.csv (+ .png)");
  ws_cmd->add_option("scenario", fb_tool.scenario_path, "Five-bar scenario file (TOML)")
      ->required()->check(CLI::ExistingFile);
  ws_cmd->add_option("--out", fb_tool.out_dir, "Output folder (default out/<scenario file stem>)");
  ws_cmd->add_option("--lift-n", ws.lift_n, "Balancer lift F_b [N]")->capture_default_str();
  ws_cmd->add_option("--step-deg", ws.step_deg, "Grid step in q1 and q2 [deg]")->capture_default_str();
  ws_cmd->add_option("--force-n", ws.forces_n, "Forces along the wall normal [N] (repeatable)");
  ws_cmd->add_flag("--no-plot", no_plot, "Do not make the PNG");

  // The elastic-joint cell's gain preconditions (Barasuol et al. Sec. 5): no bus.
  hil::runner::GainsOptions gains;
  std::vector<double> x_range{gains.map_options.x.min, gains.map_options.x.max};
  std::vector<double> y_range{gains.map_options.y.min, gains.map_options.y.max};
  std::string map_keys;
  for (const auto& k : hil::runner::gain_map_keys()) map_keys += (map_keys.empty() ? "" : ", ") + k;
  auto* gains_cmd = app.add_subcommand(
      "gains", "Elastic-joint cell: the eigenvalues of A (Barasuol et al. Eq. 30-31) for the scenario's gains "
               "and process at the worst cutting depth, concordant and discordant motion, each at its worst feed "
               "direction, and the closed forms of Eq. 37-38; last line `stable: yes|no (max real part X ...)`. "
               "Exit 0 stable, 1 unstable, 2 bad input. With --map: DIR/gain_map.csv (+ .png)");
  gains_cmd->add_option("scenario", gains.scenario_path, "Scenario file of robot.model = \"elastic2link\" (TOML)")
      ->required()->check(CLI::ExistingFile);
  gains_cmd->add_flag("--map", gains.map, "Also sweep two gains over a grid (--map-x/--x-range/--x-steps, "
                      "--map-y/--y-range/--y-steps) and write DIR/gain_map.csv (per cell: stable, Eq. 37 and "
                      "Eq. 38 met, the largest real part) and DIR/gain_map.png (the stability region)");
  gains_cmd->add_option("--map-x", gains.map_options.x.key, "Gain on the map's x axis, one of: " + map_keys +
                        " (b_m, d_m, k_m set both axes; k_d, k_p both joints)")
      ->capture_default_str();
  gains_cmd->add_option("--x-range", x_range, "First and last value of the x gain (in its key's unit: kg, N·s/m, "
                        "N/m, 1/s, 1/s², m, N·s/m², deg)")
      ->expected(2)->capture_default_str();
  gains_cmd->add_option("--x-steps", gains.map_options.x.steps, "Values of the x gain, ends included (2..1000)")
      ->capture_default_str();
  gains_cmd->add_option("--map-y", gains.map_options.y.key, "Gain on the map's y axis (keys as --map-x)")
      ->capture_default_str();
  gains_cmd->add_option("--y-range", y_range, "First and last value of the y gain")->expected(2)->capture_default_str();
  gains_cmd->add_option("--y-steps", gains.map_options.y.steps, "Values of the y gain, ends included (2..1000)")
      ->capture_default_str();
  gains_cmd->add_option("--out", gains.out_dir, "Output folder of --map (default out/<scenario file stem>)");
  gains_cmd->add_flag("--no-plot", no_plot, "With --map: do not make the PNG");

  CLI11_PARSE(app, argc, argv);
  spdlog::set_default_logger(spdlog::stderr_color_mt("hil"));
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[hil] %^%l%$ %v");
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  const auto bin = self_dir();
  fb_tool.source_dir = HIL_SOURCE_DIR;
  fb_tool.plot = !no_plot;
  if (*lift_cmd) return hil::runner::run_lift_band(fb_tool, lift);
  if (*gains_cmd) {
    gains.source_dir = HIL_SOURCE_DIR;
    gains.plot = !no_plot;
    gains.map_options.x.min = x_range[0];
    gains.map_options.x.max = x_range[1];
    gains.map_options.y.min = y_range[0];
    gains.map_options.y.max = y_range[1];
    return hil::runner::run_gains(gains);
  }
  if (*ws_cmd) return hil::runner::run_workspace(fb_tool, ws);
  if (*faults_cmd) {
    if (*replay_opt) faults.trial_seed = faults_trial_seed;
    faults.bin_dir = bin.string();
    faults.source_dir = HIL_SOURCE_DIR;
    return hil::runner::run_faults(faults);
  }
  if (*run_cmd) {
    run.report = !no_report;
    run.progress = !no_progress;
    run.bin_dir = bin.string();
    run.source_dir = HIL_SOURCE_DIR;
    return hil::runner::run_scenario(run);
  }
  sweep.hil_bin = (bin / "hil").string();
  sweep.source_dir = HIL_SOURCE_DIR;
  sweep.report = !sweep_no_report;
  if (!sweep.scheduler.empty() && sweep_cmd->count("--bus") == 0) sweep.bus = "loopback";
  return hil::runner::run_sweep(sweep);
}
