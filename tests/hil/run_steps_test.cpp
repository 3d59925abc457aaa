// The steps of `hil run` that need no bus (hil/runner/run_steps.hpp).
#include "hil/runner/run_steps.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "drivers/process/shell_quote.hpp"

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {
const std::string kShort = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

RunOptions short_run() {
  RunOptions opt;
  opt.scenario_path = kShort;
  return opt;
}
}  // namespace

TEST(RunSteps, ParseOverrideSplitsAtTheFirstEquals) {
  EXPECT_EQ(parse_override("workpiece.zeta_m=0.0025"), std::make_pair(std::string("workpiece.zeta_m"), std::string("0.0025")));
  EXPECT_EQ(parse_override("a.b=\"x=y\""), std::make_pair(std::string("a.b"), std::string("\"x=y\"")));
  EXPECT_EQ(parse_override("a.b="), std::make_pair(std::string("a.b"), std::string("")));
  EXPECT_THROW(parse_override("workpiece.zeta_m"), ScenarioError);
}

TEST(RunSteps, PrepareScenarioAppliesOverridesThenPacing) {
  auto opt = short_run();
  opt.overrides = {"pacing.period_s=0.002", "controller.f_nd_n=30.0", "scenario.name=\"renamed\""};
  opt.pacing = "realtime";
  const Scenario s = prepare_scenario(opt);
  EXPECT_DOUBLE_EQ(s.period_s, 0.002);
  EXPECT_DOUBLE_EQ(s.measure.f_nd_n, 30.0);
  EXPECT_EQ(s.pacing, "realtime");
  EXPECT_EQ(s.name, "renamed");
  EXPECT_EQ(output_folder(opt, s), fs::path("out") / "renamed");
  opt.out_dir = "/tmp/x";
  EXPECT_EQ(output_folder(opt, s), fs::path("/tmp/x"));
}

TEST(RunSteps, PrepareScenarioNamesABadOverride) {
  auto opt = short_run();
  opt.overrides = {"workpiece.zeta_m"};
  try {
    prepare_scenario(opt);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("--set workpiece.zeta_m"), std::string::npos) << e.what();
  }
  opt.overrides = {"nosuch.key=1"};
  EXPECT_THROW(prepare_scenario(opt), ScenarioError);
}

TEST(RunSteps, PrepareOutputWritesTheEffectiveScenario) {
  const fs::path out = fs::temp_directory_path() / ("run_steps_test_" + std::to_string(::getpid())) / "a" / "b";
  auto opt = short_run();
  opt.overrides = {"workpiece.zeta_m=0.0025"};
  const std::string config = prepare_output(out, prepare_scenario(opt));
  EXPECT_EQ(config, (out / "scenario.toml").string());
  const Scenario again = Scenario::load(config);
  EXPECT_EQ(again.table["workpiece"]["zeta_m"].value<double>().value_or(-1), 0.0025);
  fs::remove_all(out.parent_path().parent_path());
}

TEST(RunSteps, VcanRerunCommandRepeatsEveryOption) {
  auto opt = short_run();
  opt.interface = "vcan2";
  opt.out_dir = "out/my run";
  opt.pacing = "realtime";
  opt.overrides = {"workpiece.rigidity=\"high\""};
  EXPECT_EQ(hil::process::shell_command(vcan_rerun_argv(opt)),
            "build/bin/hil run " + kShort + " --can vcan2 --out 'out/my run' --pacing realtime "
            "--set 'workpiece.rigidity=\"high\"'");
}

TEST(RunSteps, ReportRunsPython3OnTheScriptWithoutAShell) {
  const auto argv = report_argv("/src/it's here", "/out/a b");
  ASSERT_EQ(argv.size(), 3u);
  EXPECT_EQ(argv[0], "/usr/bin/python3");
  EXPECT_EQ(argv[1], "/src/it's here/tools/report.py");
  EXPECT_EQ(argv[2], "/out/a b");
}
