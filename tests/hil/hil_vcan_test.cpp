// End to end over real SocketCAN (label vcan): `hil run` starts the plant and
// the controller as processes on a vcan interface; the summary is checked
// against the physics, and the runner's failure paths are exercised.
#include <gtest/gtest.h>

#include "drivers/process/child_process.hpp"
#include "drivers/process/shell_quote.hpp"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using hil::process::shell_command;
using hil::process::shell_quote;

namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

struct Result {
  int status = -1;
  std::string output;
};

// Runs `command` under /bin/sh (stdout and stderr together), up to 14 min.
Result run(const std::string& command) {
  const auto r = hil::process::run({"/bin/sh", "-c", command}, std::chrono::minutes(14));
  return {r.status, r.output};
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double number(const std::string& json, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) {
    ADD_FAILURE() << "no key " << key << " in summary";
    return std::nan("");
  }
  return std::stod(m[1]);
}

// One folder per test process (mkdtemp), so two runs of the suite at once
// (two CI checkouts, a developer and CI) cannot write over each other.
const fs::path& test_root() {
  static const fs::path root = [] {
    std::string t = (fs::temp_directory_path() / "hil_vcan_test_XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp " + t + " failed");
    return fs::path(t);
  }();
  return root;
}

fs::path out_dir(const std::string& name) {
  auto d = test_root() / name;
  fs::remove_all(d);
  return d;
}

// The shell command line of `hil run` (every argument quoted).
std::string hil_run(const std::string& scenario, const std::string& iface, const fs::path& out,
                    const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{kBin + "/hil", "run", scenario, "--can", iface, "--out", out.string(),
                                "--no-progress", "--no-report"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return shell_command(argv);
}

// Removes the keys that measure the machine, not the physics.
std::string physics_only(std::string json) {
  json = std::regex_replace(json, std::regex("\"wall_s\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex("\"max_cycle_compute_us\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex("\"overruns\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex("\"bus_load_worst_case\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex(",?\n *\"cycle_timing\": [^\n]*"), "");
  return json;
}

const std::string kShort = kSrc + "/tests/hil/short_following.toml";

// TPDO2 frames of drives 1 and 2 in a recorded bus log.
int tpdo2_frames(const fs::path& bus_log) {
  std::ifstream bus(bus_log);
  int n = 0;
  for (std::string line; std::getline(bus, line);)
    if (line.find(" 281#") != std::string::npos || line.find(" 282#") != std::string::npos) ++n;
  return n;
}

}  // namespace

TEST(HilRun, SurfaceFollowingRegulatesTheNormalForce) {
  const auto out = out_dir("following");
  const auto r = run(hil_run(kShort, "vcan0", out));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto json = read_file(out / "summary.json");
  // Steady constrained phase: f_n within 3 N of f_nd = 45 N, small ripple.
  EXPECT_NEAR(number(json, "force_mean_n"), 45.0, 3.0) << json;
  EXPECT_LT(number(json, "force_rms_error_n"), 5.0) << json;
  // ζ = 0: the tool lands at rest and force control ramps up: no impact peak
  // above the paper's ~56 N, and at most one micro-bounce (measured: a 5 N
  // touch at 0.5 mm/s with a 7 µm lift-off before the ramp presses it on).
  EXPECT_LE(number(json, "bounces"), 1.0) << json;
  EXPECT_LT(number(json, "peak_normal_force_n"), 70.0) << json;
  EXPECT_GT(number(json, "peak_normal_force_n"), 40.0) << json;
  // 6 s task + 25 tare cycles at 4 ms.
  EXPECT_EQ(number(json, "cycles"), 1500.0 + 25.0) << json;
  // Bus: SYNC + READ_SG + 2 TPDO1 + 2 TPDO2 + 2 sensor replies + 2 RPDO1 at least.
  EXPECT_GE(number(json, "bits_per_cycle"), 55.0 + 55.0 + 2 * 135.0 + 2 * 95.0 + 135.0 + 115.0 + 2 * 95.0);
  // In lockstep the drives send TPDO2 {statusword, torque actual} with every
  // SYNC (transmission type 1, hil/controller/bus_setup.cpp), so the enable
  // walk sees each SYNC's state: one per drive and cycle at least.
  EXPECT_GE(tpdo2_frames(out / "bus.log"), 2 * 1525) << "TPDO2 frames in bus.log";
  for (const char* f : {"controller.csv", "truth.csv", "bus.log", "scenario.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // The recorded bus log is candump -l text that candump's parsers accept.
  std::ifstream log(out / "bus.log");
  std::string first;
  std::getline(log, first);
  EXPECT_TRUE(std::regex_match(first, std::regex(R"(\(\d+\.\d{6}\) vcan0 [0-9A-F]{3}#[0-9A-F]*)"))) << first;
}

TEST(HilRun, LockstepRunsAreDeterministic) {
  const auto a = out_dir("det_a"), b = out_dir("det_b");
  const auto ra = run(hil_run(kShort, "vcan1", a));
  ASSERT_EQ(ra.status, 0) << ra.output;
  const auto rb = run(hil_run(kShort, "vcan1", b));
  ASSERT_EQ(rb.status, 0) << rb.output;
  EXPECT_EQ(physics_only(read_file(a / "summary.json")), physics_only(read_file(b / "summary.json")));
  EXPECT_EQ(read_file(a / "truth.csv"), read_file(b / "truth.csv"));
}

// The CSV's rows with the named columns dropped (those that measure the
// machine: compute and cycle times, overruns, wall clock).
std::vector<std::string> rows_without(const fs::path& csv, const std::vector<std::string>& drop) {
  std::ifstream in(csv);
  std::string line;
  std::vector<bool> keep;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (keep.empty())
      for (const auto& c : cells) keep.push_back(std::find(drop.begin(), drop.end(), c) == drop.end());
    std::string row;
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (i >= keep.size() || keep[i]) row += cells[i] + ",";
    rows.push_back(row);
  }
  return rows;
}

// The in-process run (--bus loopback) is the vcan run without the kernel:
// the same lockstep scenario over vcan0 and over the loopback bus gives the
// same figures and the same physics, row by row.
TEST(HilRun, LoopbackAndVcanLockstepRunsAgree) {
  const auto vcan = out_dir("agree_vcan"), loop = out_dir("agree_loopback");
  const auto rv = run(hil_run(kShort, "vcan0", vcan));
  ASSERT_EQ(rv.status, 0) << rv.output;
  const auto rl = run(hil_run(kShort, "vcan0", loop, {"--bus", "loopback"}));
  ASSERT_EQ(rl.status, 0) << rl.output;
  const auto jv = read_file(vcan / "summary.json"), jl = read_file(loop / "summary.json");
  for (const char* key : {"peak_normal_force_n", "peak_measured_normal_force_n", "bounces", "force_mean_n",
                          "force_std_n", "force_rms_error_n", "tangential_rms_error_m", "normal_rms_error_m",
                          "xi_estimate", "first_contact_s", "removed_volume_m3", "cycles", "sim_s"}) {
    const double a = number(jv, key), b = number(jl, key);
    EXPECT_NEAR(a, b, 1e-9 * std::max(1.0, std::abs(a))) << key;
  }
  std::smatch mv, ml;
  const std::regex p_hat("\"p_hat_final\": \\[([^\\]]*)\\]");
  ASSERT_TRUE(std::regex_search(jv, mv, p_hat) && std::regex_search(jl, ml, p_hat)) << jv << jl;
  EXPECT_EQ(mv[1].str(), ml[1].str());
  EXPECT_EQ(number(jv, "cycles"), 1525.0);
  const auto tv = rows_without(vcan / "truth.csv", {}), tl = rows_without(loop / "truth.csv", {});
  EXPECT_GT(tv.size(), 1500u);
  EXPECT_EQ(tv.size(), tl.size());
  EXPECT_TRUE(tv == tl) << "truth.csv differs";
  const std::vector<std::string> timing = {"compute_us", "cycle_us", "overrun", "wall_s"};
  const auto cv = rows_without(vcan / "controller.csv", timing), cl = rows_without(loop / "controller.csv", timing);
  EXPECT_EQ(cv.size(), 1526u);  // header + 1525 cycles
  ASSERT_EQ(cv.size(), cl.size());
  for (std::size_t i = 0; i < cv.size(); ++i) ASSERT_EQ(cv[i], cl[i]) << "controller.csv row " << i;
  std::printf("vcan %.2f s wall, loopback %.2f s wall for %.2f s simulated\n", number(jv, "wall_s"),
              number(jl, "wall_s"), number(jv, "sim_s"));
}

// The paper's finishing run: its constant grinding coefficient (ξ̂ = the
// scenario's ξ = 1.5, not adapted). Measured in process on 2026-12-21:
// f_n 15.00 N, RMS error 0.12 N.
TEST(HilRun, FinishingMode2HoldsTheForceWithThePapersConstantXi) {
  const auto out = out_dir("mode2");
  const auto r = run(hil_run(kSrc + "/hil/scenarios/finishing_mode2.toml", "vcan2", out));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto json = read_file(out / "summary.json");
  EXPECT_NEAR(number(json, "force_mean_n"), 15.0, 2.0) << json;
  EXPECT_LT(number(json, "force_rms_error_n"), 0.5) << json;
  EXPECT_EQ(number(json, "xi_estimate"), 1.5) << json;
  EXPECT_GT(number(json, "removed_volume_m3"), 0.0) << json;
}

TEST(HilRun, MissingInterfaceIsNamedWithTheFix) {
  const auto r = run(hil_run(kShort, "vcan99", out_dir("missing")));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("vcan99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vcan-up"), std::string::npos) << r.output;
}

TEST(HilRun, BadScenarioNamesTheField) {
  const auto bad = test_root() / "bad_scenario.toml";
  std::ofstream(bad) << "[controller]\nlamda_in_nm = 0.6\n";
  const auto r = run(hil_run(bad.string(), "vcan0", out_dir("bad")));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("controller.lamda_in_nm"), std::string::npos) << r.output;
}

TEST(HilRun, ADyingChildFailsTheRunWithItsError) {
  const auto out = out_dir("dies");
  // Kill the plant once the controller runs the task; the runner must stop
  // the controller and report the plant's death.
  const std::string killer =
      "( for i in $(seq 1 600); do if grep -q 'Operation enabled' " + shell_quote((out / "controller.log").string()) +
      " 2>/dev/null; then pkill -KILL -f " + shell_quote("^" + kBin + "/plant --can vcan3") +
      "; exit 0; fi; sleep 0.1; done ) &";
  const auto r = run(killer + " " + hil_run(kShort, "vcan3", out));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("plant ended during the run (killed by SIGKILL)"), std::string::npos) << r.output;
}

// The realtime pacing against the ODE plant: SYNC every 4 ms on the
// controller's clock, the task completes and the summary reports the
// overruns. Under TCG the physics takes about half the period and the VM
// stalls now and then (realtime_plant.toml says how it copes), so the overrun
// count is printed, not asserted; the physics of the steady phase is.
TEST(HilRun, RealtimeRunAgainstThePlantReportsItsOverruns) {
  const auto out = out_dir("realtime_plant");
  const auto r = run(hil_run(kSrc + "/tests/hil/realtime_plant.toml", "vcan0", out));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string json = read_file(out / "summary.json");
  EXPECT_EQ(number(json, "cycles"), 1525) << json;
  const double overruns = number(json, "overruns");
  EXPECT_GE(overruns, 0) << json;
  EXPECT_LE(overruns, 1525) << json;
  EXPECT_NEAR(number(json, "force_mean_n"), 45.0, 2.0) << json;
  EXPECT_LT(number(json, "force_rms_error_n"), 2.0) << json;
  std::printf("realtime 4 ms against the plant: %.0f overruns of 1525 cycles, peak f_n %.1f N, %.0f bounces\n",
              overruns, number(json, "peak_normal_force_n"), number(json, "bounces"));
  // The controller said so too.
  EXPECT_NE(read_file(out / "controller.log").find("overruns"), std::string::npos);
  // In realtime TPDO2 goes out on a statusword change only (transmission
  // type 255, as on the lab's bus), not with every torque: a handful per
  // drive (the enable walk, the shutdown), not one per cycle.
  EXPECT_LT(tpdo2_frames(out / "bus.log"), 30) << "TPDO2 frames in bus.log";
}

// The realtime pacing against two drive-emu processes and an ft-emu (light
// devices, so the machine keeps up): the controller sends SYNC every 4 ms on
// the monotonic clock, runs the whole task and reports its overruns. The
// overrun count is a measurement (printed, quoted in the notes), not
// asserted; what is asserted is that every cycle ran and was logged and that
// the SYNCs were paced by the clock (the run cannot end sooner than
// cycles × 4 ms, which lockstep pacing would).
// In the TCG VM (tools/vcan-vm boots with clocksource=tsc: reading the
// emulated HPET costs tens of microseconds) a cycle takes ~1.5 ms median
// from SYNC to torques out; pinning every process to one vCPU made it
// worse (half the cycles overran), so the processes are not pinned.
TEST(ControllerRealtime, RunsTheTaskAt4msAndReportsOverruns) {
  const std::string b = shell_quote(kBin) + "/";
  // Joint angles of home C = (0.20, 0.35) m, elbow up; load inertias close
  // to the arm's diagonal of M at C (p1 + 2 p3 cos q2 ≈ 3.0, p2 = 0.12 kg·m²).
  // The drives' SYNC-loss supervision is widened to 250 periods (1 s) by the
  // controller (realtime_4ms.toml) for the VM's stalls: at 25 periods a
  // drive faulted with SYNC loss in CI.
  const std::string devices =
      b + "drive-emu --can vcan0 --node-id 1 --inertia-kgm2 3.0 --viscous-nms 1 --rated-torque-nm 245 "
          "--initial-position-rad 0.157748598617655 >/dev/null 2>&1 & " +
      b + "drive-emu --can vcan0 --node-id 2 --inertia-kgm2 0.12 --viscous-nms 0.1 --rated-torque-nm 40 "
          "--initial-position-rad 2.237946866091115 >/dev/null 2>&1 & " +
      b + "ft-emu --can vcan0 --base 1 >/dev/null 2>&1 & sleep 1; ";
  const auto log = test_root() / "controller_realtime.csv";
  const auto r = run(devices + b + "controller --can vcan0 --config " +
                     shell_quote(kSrc + "/tests/hil/realtime_4ms.toml") + " --log " + shell_quote(log.string()) +
                     "; rc=$?; pkill -f " + shell_quote("^" + kBin + "/drive-emu") + "; pkill -f " +
                     shell_quote("^" + kBin + "/ft-emu") + "; exit $rc");
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(overruns (\d+) of (\d+) cycles)"))) << r.output;
  EXPECT_EQ(std::stoi(m[2]), 1525);
  std::printf("realtime 4 ms: %s overruns of %s cycles\n", m[1].str().c_str(), m[2].str().c_str());
  // Every cycle was logged.
  std::ifstream in(log);
  std::string line;
  std::getline(in, line);
  long rows = 0;
  std::string last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 1525);
  ASSERT_FALSE(last.empty());
  // Paced by the clock: the last cycle started no sooner than 1524 periods
  // after the first (wall_s is the last column, seconds since the first SYNC).
  const double last_wall_s = std::stod(last.substr(last.rfind(',') + 1));
  EXPECT_GE(last_wall_s, 1524 * 0.004) << last;
}

// controller --probe against the plant process on vcan0: every device of
// the list answers as configured (exit 0); with the configuration's sensor
// base moved to 0x02 the probe finds the board at 0x01 and names the key
// (exit 1); no drive leaves Switch on disabled (the plant is still serving
// afterwards and its log shows no enable).
TEST(ControllerProbe, FindsThePlantsDevicesAndNamesAWrongSensorBase) {
  const std::string b = shell_quote(kBin) + "/";
  const auto wrong = test_root() / "probe_wrong_base.toml";
  {
    std::ofstream out(wrong);
    out << read_file(kShort) << "\n[devices]\nsensor_base = 0x02\n";
  }
  const std::string plant = b + "plant --can vcan0 --config " + shell_quote(kShort) + " >/dev/null 2>&1 & sleep 1; ";
  const std::string stop = "; rc=$?; pkill -f " + shell_quote("^" + kBin + "/plant") + "; exit $rc";
  const auto ok = run(plant + b + "controller --probe --can vcan0 --config " + shell_quote(kShort) + stop);
  EXPECT_EQ(ok.status, 0) << ok.output;
  EXPECT_NE(ok.output.find("probe: every device of the list answers as configured"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("serial 'FTEMU001' at base 0x01"), std::string::npos) << ok.output;
  const auto bad = run(plant + b + "controller --probe --can vcan0 --config " + shell_quote(wrong.string()) + stop);
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("set devices.sensor_base = 0x01"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("probe: 1 problem"), std::string::npos) << bad.output;
}

// ---- The five-bar cell (Uddin & Nasu) over vcan: two CiA 402 drives and the
// CiA 401 analogue input module of the plant process, the controller process.

const std::string kFivebarSim = kSrc + "/hil/scenarios/fivebar_simulation.toml";

// Lockstep over vcan equals the in-process run row by row (truth and the
// controller's log), and meets the issue's figures: f_n within 0.2 N RMS of
// 5 N, the path error along the wall below 1 mm, both motors inside their
// limits with no saturated cycle.
TEST(FivebarRun, LockstepOverVcanMeetsTheTargetsAndEqualsTheLoopbackRun) {
  const auto vcan = out_dir("fivebar_vcan"), loop = out_dir("fivebar_loopback");
  const auto rv = run(hil_run(kFivebarSim, "vcan1", vcan));
  ASSERT_EQ(rv.status, 0) << rv.output;
  const auto rl = run(hil_run(kFivebarSim, "vcan1", loop, {"--bus", "loopback"}));
  ASSERT_EQ(rl.status, 0) << rl.output;
  const auto jv = read_file(vcan / "summary.json");
  EXPECT_NEAR(number(jv, "force_mean_n"), 5.0, 0.05) << jv;
  EXPECT_LT(number(jv, "force_rms_error_n"), 0.2) << jv;
  EXPECT_LT(number(jv, "tangential_rms_error_m"), 1e-3) << jv;
  EXPECT_EQ(number(jv, "saturated_cycles"), 0) << jv;
  EXPECT_EQ(number(jv, "cycles"), 2900) << jv;
  EXPECT_EQ(physics_only(jv), physics_only(read_file(loop / "summary.json")));
  EXPECT_TRUE(read_file(vcan / "truth.csv") == read_file(loop / "truth.csv")) << "truth.csv differs";
  const std::vector<std::string> timing = {"compute_us", "cycle_us", "overrun", "wall_s"};
  EXPECT_TRUE(rows_without(vcan / "controller.csv", timing) == rows_without(loop / "controller.csv", timing));
  // The CiA 401 module's TPDO1 (0x183) is on the bus with the drives' PDOs.
  EXPECT_NE(read_file(vcan / "bus.log").find(" vcan1 183#"), std::string::npos);
  std::printf("five-bar lockstep: vcan %.2f s wall, loopback %.2f s wall for %.2f s simulated\n",
              number(jv, "wall_s"), number(read_file(loop / "summary.json"), "wall_s"), number(jv, "sim_s"));
}

// Without the balancer motor 1 cannot give the force near the path's end:
// the law's saturation stop ends the run (exit non-zero, the stop named, the
// drives disabled by the controller).
TEST(FivebarRun, WithoutTheBalancerTheSaturationStopEndsTheRun) {
  const auto out = out_dir("fivebar_no_balancer");
  const auto r = run(hil_run(kSrc + "/hil/scenarios/fivebar_no_balancer.toml", "vcan2", out));
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("sustained torque saturation"), std::string::npos) << r.output;
  const std::string log = read_file(out / "controller.log");
  EXPECT_NE(log.find("saturation_stop"), std::string::npos) << log;
  EXPECT_NE(log.find("drives disabled"), std::string::npos) << log;
  EXPECT_EQ(log.find("over range"), std::string::npos) << log;
}

// Realtime pacing (SYNC every 4 ms on the monotonic clock) against the plant
// process: the task runs to its end and the force is held; overruns are a
// measurement of the (TCG) machine, printed, not asserted. As in
// tests/hil/realtime_plant.toml (which says why): plant step 1 ms with the
// sensor sampled at 1 kHz (under TCG the 0.1 ms step takes ~5x the period;
// in process this step changes f_n by < 0.01 N), late feedback held up to
// 100 cycles, the drives' SYNC supervision 250 periods (1 s).
TEST(FivebarRun, RealtimeOverVcanHoldsTheForce) {
  const auto out = out_dir("fivebar_realtime");
  const auto r = run(hil_run(kFivebarSim, "vcan3", out,
                             {"--pacing", "realtime", "--set", "plant.step_s=1e-3", "--set",
                              "devices.sensor_sample_period_s=1e-3", "--set", "pacing.deadline_fraction=1.0", "--set",
                              "pacing.max_late_cycles=100", "--set", "pacing.drive_sync_timeout_periods=250", "--set",
                              "devices.drive_heartbeat_timeout_ms=1000"}));
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string json = read_file(out / "summary.json");
  EXPECT_EQ(number(json, "cycles"), 2900) << json;
  EXPECT_NEAR(number(json, "force_mean_n"), 5.0, 0.3) << json;
  EXPECT_LT(number(json, "force_rms_error_n"), 0.5) << json;
  EXPECT_LT(number(json, "tangential_rms_error_m"), 1e-3) << json;
  std::printf("five-bar realtime 4 ms: %.0f overruns of 2900 cycles, f_n %.3f N (RMS error %.3f N), %.0f saturated\n",
              number(json, "overruns"), number(json, "force_mean_n"), number(json, "force_rms_error_n"),
              number(json, "saturated_cycles"));
}

// ---- The elastic-joint cell (Barasuol) over vcan: the plant process with
// two geared drives (motor encoder in TPDO1, load-side encoder in TPDO3)
// and the ATI sensor, the controller process at 0.5 ms lockstep. The vcan
// run equals the in-process run (truth and summary) and cuts the bead down
// to at most 1 mm.
TEST(ElasticRun, LockstepOverVcanEqualsTheLoopbackRunAndCutsTheBead) {
  const std::string scenario = kSrc + "/hil/scenarios/elastic_ic.toml";
  const auto vcan = out_dir("elastic_vcan"), loop = out_dir("elastic_loopback");
  const auto rv = run(hil_run(scenario, "vcan2", vcan));
  ASSERT_EQ(rv.status, 0) << rv.output;
  const auto rl = run(hil_run(scenario, "vcan2", loop, {"--bus", "loopback"}));
  ASSERT_EQ(rl.status, 0) << rl.output;
  const auto jv = read_file(vcan / "summary.json");
  EXPECT_LE(number(jv, "remaining_height_max_m"), 1e-3) << jv;
  EXPECT_EQ(number(jv, "saturated_cycles"), 0) << jv;
  EXPECT_EQ(physics_only(jv), physics_only(read_file(loop / "summary.json")));
  EXPECT_TRUE(read_file(vcan / "truth.csv") == read_file(loop / "truth.csv")) << "truth.csv differs";
  EXPECT_NE(read_file(vcan / "bus.log").find(" vcan2 381#"), std::string::npos);
  std::printf("elastic lockstep 0.5 ms: vcan %.2f s wall, loopback %.2f s wall for %.2f s simulated\n",
              number(jv, "wall_s"), number(read_file(loop / "summary.json"), "wall_s"), number(jv, "sim_s"));
}

namespace {

// A vcan interface with `mtu` (72: CAN FD) for one test: created (and
// deleted) when root, as in tools/vcan-vm; otherwise `fallback` if it
// already has that MTU. problem() says why it cannot be used.
class VcanWithMtu {
 public:
  VcanWithMtu(int mtu, std::string fallback) : mtu_(mtu) {
    if (::geteuid() != 0) {
      name_ = std::move(fallback);
      return;
    }
    name_ = "vcanm" + std::to_string(mtu) + "x" + std::to_string(::getpid() % 10000);
    const auto r = run("ip link add dev " + name_ + " mtu " + std::to_string(mtu) + " type vcan && ip link set dev " +
                       name_ + " up");
    created_ = r.status == 0;
    if (!created_) problem_ = "cannot create " + name_ + ": " + r.output;
  }
  ~VcanWithMtu() {
    if (created_) run("ip link delete dev " + name_);
  }
  const std::string& name() const { return name_; }
  /// Empty when usable.
  std::string problem() const {
    if (!problem_.empty()) return problem_;
    std::ifstream in("/sys/class/net/" + name_ + "/mtu");
    int have = -1;
    in >> have;
    if (have == mtu_) return {};
    return name_ + " has MTU " + std::to_string(have) + ", this test needs " + std::to_string(mtu_) +
           " (run it as root, e.g. in tools/vcan-vm, or `sudo ip link set " + name_ + " down && sudo ip link set " +
           name_ + " mtu " + std::to_string(mtu_) + " && sudo ip link set " + name_ + " up`)";
  }

 private:
  int mtu_;
  std::string name_, problem_;
  bool created_ = false;
};

// The data bytes of every `ID##F<data>` line of `id` (e.g. "181") in a bus log.
std::vector<std::size_t> fd_lengths(const std::string& log, const std::string& id) {
  std::vector<std::size_t> out;
  const std::string key = " " + id + "##";
  for (auto at = log.find(key); at != std::string::npos; at = log.find(key, at + 1)) {
    const auto data = at + key.size() + 1;  // past the flags nibble
    out.push_back((log.find('\n', data) - data) / 2);
  }
  return out;
}

}  // namespace

// The elastic cell on CAN FD (devices.can_fd, docs/bus.md), a shorter pass
// (the first 2 cm of the bead): over a vcan interface with MTU 72 the two
// processes give the in-process FD run's figures and truth.csv, and the
// recorded bus holds each drive's 16-byte FD TPDO1 and no TPDO3.
// The vcan run is pinned to one CPU (taskset -c 0): unpinned on the VM's two
// vCPUs the plant received, once in 12 000 cycles, an RPDO after the SYNC the
// controller sent right behind it (our reading: the frames a CPU loops back
// wait in that CPU's receive queue), so the drive applied that torque one
// period later; the run stays valid but no longer equals the in-process one.
// A classic run unpinned diverged the same way; pinned, the FD run matched.
TEST(ElasticRun, FdLockstepOverVcanEqualsTheLoopbackFdRun) {
  const VcanWithMtu iface(72, "vcan2");
  if (const auto why = iface.problem(); !why.empty()) GTEST_SKIP() << why;
  const std::string scenario = kSrc + "/hil/scenarios/elastic_ic.toml";
  const std::vector<std::string> fd = {"--set", "devices.can_fd=true", "--set", "trajectory.path_end_m=[0.17, 0.0]"};
  const auto vcan = out_dir("elastic_fd_vcan"), loop = out_dir("elastic_fd_loopback");
  const auto rv = run("taskset -c 0 " + hil_run(scenario, iface.name(), vcan, fd));
  ASSERT_EQ(rv.status, 0) << rv.output;
  std::vector<std::string> in_process = fd;
  in_process.insert(in_process.end(), {"--bus", "loopback"});
  const auto rl = run(hil_run(scenario, iface.name(), loop, in_process));
  ASSERT_EQ(rl.status, 0) << rl.output;
  const auto jv = read_file(vcan / "summary.json");
  EXPECT_EQ(physics_only(jv), physics_only(read_file(loop / "summary.json")));
  EXPECT_TRUE(read_file(vcan / "truth.csv") == read_file(loop / "truth.csv")) << "truth.csv differs";
  const std::string bus = read_file(vcan / "bus.log");
  for (const char* id : {"181", "182"}) {
    const auto lengths = fd_lengths(bus, id);
    ASSERT_FALSE(lengths.empty()) << "no FD frame on 0x" << id;
    EXPECT_TRUE(std::all_of(lengths.begin(), lengths.end(), [](std::size_t n) { return n == 16; })) << id;
  }
  EXPECT_EQ(bus.find(" " + iface.name() + " 381#"), std::string::npos);
  EXPECT_EQ(bus.find(" " + iface.name() + " 382#"), std::string::npos);
  for (const char* id : {"181", "182"}) {  // no classic TPDO1: "ID#" followed by data, not "##"
    const std::string classic = " " + iface.name() + " " + id + "#";
    for (auto at = bus.find(classic); at != std::string::npos; at = bus.find(classic, at + 1))
      EXPECT_EQ(bus[at + classic.size()], '#') << "a classic TPDO1: " << bus.substr(at, 40);
  }
  std::printf("elastic FD lockstep 0.5 ms (short pass, one CPU): vcan %.2f s wall, loopback %.2f s wall for %.2f s simulated; "
              "bits per cycle median %.1f\n",
              number(jv, "wall_s"), number(read_file(loop / "summary.json"), "wall_s"), number(jv, "sim_s"),
              number(jv, "bits_per_cycle_median"));
}

// An FD cell on an interface without FD support is refused before the
// plant starts, naming the interface and the fix.
TEST(ElasticRun, FdOnAClassicInterfaceIsRefusedNamingTheFix) {
  const VcanWithMtu iface(16, "vcan2");
  if (const auto why = iface.problem(); !why.empty()) GTEST_SKIP() << why;
  const auto out = out_dir("elastic_fd_refused");
  const auto r = run(hil_run(kSrc + "/hil/scenarios/elastic_ic.toml", iface.name(), out,
                             {"--set", "devices.can_fd=true"}));
  EXPECT_NE(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("devices.can_fd = true"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(iface.name() + " has MTU 16"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("mtu 72"), std::string::npos) << r.output;
}
