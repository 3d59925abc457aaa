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
  // The typical cycle is exactly that, 820 bits: TPDO2 goes out only on a
  // statusword change, not with every new torque value (+2 x 95 bits).
  // (Heartbeats are wall-clock periodic, so their share per lockstep cycle
  // depends on the machine's speed: the mean is not checked.)
  EXPECT_DOUBLE_EQ(number(json, "bits_per_cycle_median"), 820.0) << json;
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
