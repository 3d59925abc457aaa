// End to end over real SocketCAN (label vcan): `hil run` starts the plant and
// the controller as processes on a vcan interface; the summary is checked
// against the physics, and the runner's failure paths are exercised.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

struct Result {
  int status = -1;
  std::string output;
};

Result run(const std::string& command) {
  Result r;
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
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

fs::path out_dir(const std::string& name) {
  auto d = fs::temp_directory_path() / ("hil_vcan_test_" + name);
  fs::remove_all(d);
  return d;
}

std::string hil_run(const std::string& scenario, const std::string& iface, const fs::path& out,
                    const std::string& extra = "") {
  return kBin + "/hil run " + scenario + " --can " + iface + " --out " + out.string() +
         " --no-progress --no-report " + extra;
}

// Removes the keys that measure the machine, not the physics.
std::string physics_only(std::string json) {
  json = std::regex_replace(json, std::regex("\"wall_s\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex("\"max_cycle_compute_us\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex("\"overruns\": [^\n]*\n"), "");
  json = std::regex_replace(json, std::regex("\"bus_load_worst_case\": [^\n]*\n"), "");
  return json;
}

const std::string kShort = kSrc + "/tests/hil/short_following.toml";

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
  // Bus: SYNC + READ_SG + 2 TPDO1 + 2 sensor replies + 2 RPDO1 at least.
  EXPECT_GE(number(json, "bits_per_cycle"), 55.0 + 55.0 + 2 * 135.0 + 135.0 + 115.0 + 2 * 95.0);
  // TPDO2 {statusword, torque actual} goes out on a statusword change only,
  // not with every new torque value: a handful per drive (the enable walk,
  // the shutdown), not one per cycle.
  {
    std::ifstream bus(out / "bus.log");
    std::string line;
    int tpdo2 = 0;
    while (std::getline(bus, line))
      if (line.find(" 281#") != std::string::npos || line.find(" 282#") != std::string::npos) ++tpdo2;
    EXPECT_LT(tpdo2, 30) << "TPDO2 frames in bus.log";
  }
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

TEST(HilRun, FinishingMode2ConvergesXi) {
  const auto out = out_dir("mode2");
  const auto r = run(hil_run(kSrc + "/hil/scenarios/finishing_mode2.toml", "vcan2", out));
  ASSERT_EQ(r.status, 0) << r.output;
  const auto json = read_file(out / "summary.json");
  EXPECT_NEAR(number(json, "force_mean_n"), 15.0, 2.0) << json;
  EXPECT_NEAR(number(json, "xi_estimate"), 1.5, 0.3) << json;
  EXPECT_GT(number(json, "removed_volume_m3"), 0.0) << json;
}

TEST(HilRun, MissingInterfaceIsNamedWithTheFix) {
  const auto r = run(hil_run(kShort, "vcan99", out_dir("missing")));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("vcan99"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vcan-up"), std::string::npos) << r.output;
}

TEST(HilRun, BadScenarioNamesTheField) {
  const auto bad = fs::temp_directory_path() / "hil_bad_scenario.toml";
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
      "( for i in $(seq 1 600); do if grep -q 'Operation enabled' " + (out / "controller.log").string() +
      " 2>/dev/null; then pkill -KILL -f '^" + kBin + "/plant --can vcan3'; exit 0; fi; sleep 0.1; done ) &";
  const auto r = run(killer + " " + hil_run(kShort, "vcan3", out));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("plant ended during the run (killed by SIGKILL)"), std::string::npos) << r.output;
}

// The realtime pacing against two drive-emu processes and an ft-emu (light
// devices, so the machine keeps up): the controller sends SYNC every 4 ms on
// the monotonic clock, runs the whole task and reports its overruns. The
// overrun count is a measurement (quoted in the notes), not asserted.
// Disabled: under TCG (tools/vcan-vm) the 4 ms realtime loop could not be
// held reliably on 2026-12-14 (measured failures: TPDOs 3 cycles late in a
// row, a drive heartbeat silent > 150 ms, F/T replies out of order after a
// late cycle). Run it where vcan is native:
//   ctest --test-dir build -R ControllerRealtime -L vcan --gtest_also_run_disabled_tests
TEST(ControllerRealtime, DISABLED_RunsTheTaskAt4msAndReportsOverruns) {
  const std::string b = kBin + "/";
  // All on one CPU: under TCG a wake-up across vCPUs costs milliseconds, on
  // one vCPU a frame round trip is ~0.2 ms (bench_socketcan). The drives'
  // SYNC-loss supervision is widened to 25 periods (100 ms) for the VM's
  // scheduling hiccups; the controller tolerates 2 late cycles in a row.
  const std::string one_cpu = "taskset -c 0 ";
  // Joint angles of home C = (0.20, 0.35) m, elbow up; load inertias close
  // to the arm's diagonal of M at C (p1 + 2 p3 cos q2 ≈ 3.0, p2 = 0.12 kg·m²).
  const std::string devices =
      one_cpu + b + "drive-emu --can vcan0 --node-id 1 --inertia-kgm2 3.0 --viscous-nms 1 --rated-torque-nm 245 "
          "--initial-position-rad 0.157748598617655 --sync-timeout-factor 25 >/dev/null 2>&1 & " +
      one_cpu + b + "drive-emu --can vcan0 --node-id 2 --inertia-kgm2 0.12 --viscous-nms 0.1 --rated-torque-nm 40 "
          "--initial-position-rad 2.237946866091115 --sync-timeout-factor 25 >/dev/null 2>&1 & " +
      one_cpu + b + "ft-emu --can vcan0 --base 1 >/dev/null 2>&1 & sleep 1; ";
  const auto log = fs::temp_directory_path() / "controller_realtime.csv";
  const auto r = run(devices + one_cpu + b + "controller --can vcan0 --config " + kSrc +
                     "/tests/hil/realtime_4ms.toml --log " +
                     log.string() + "; rc=$?; pkill -f '^" + b + "drive-emu'; pkill -f '^" + b +
                     "ft-emu'; exit $rc");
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
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 1525);
}
