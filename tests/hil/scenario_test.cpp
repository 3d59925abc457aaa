#include "hil/lib/scenario.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace hil::runner;

namespace {
std::string write_file(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    Scenario::load(write_file("scenario_test.toml", text));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scenario, ReadsRunnerSectionsWithDefaults) {
  auto s = Scenario::load(write_file("s1.toml", "[scenario]\nname = \"demo\"\n[pacing]\nperiod_s = 0.001\n"));
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.pacing, "lockstep");
  EXPECT_DOUBLE_EQ(s.period_s, 0.001);
  EXPECT_DOUBLE_EQ(s.measure.f_nd_n, 45.0);
}

TEST(Scenario, UnknownSectionAndKeyAreNamed) {
  EXPECT_NE(error_of("[workpeice]\nzeta_m = 0\n").find("[workpeice]"), std::string::npos);
  EXPECT_NE(error_of("[measure]\nimpact_window = 1\n").find("measure.impact_window"), std::string::npos);
  EXPECT_NE(error_of("[pacing]\nmode = \"fast\"\n").find("pacing.mode"), std::string::npos);
  EXPECT_NE(error_of("[pacing]\nperiod_s = \"4ms\"\n").find("pacing.period_s"), std::string::npos);
  EXPECT_NE(error_of("[pacing\n").find(":1:"), std::string::npos);
}

TEST(Scenario, OverridesApplyAndAreChecked) {
  auto s = Scenario::load(write_file("s2.toml", "[workpiece]\nzeta_m = 0.0\n"));
  s.set("workpiece.zeta_m", "0.0025");
  EXPECT_DOUBLE_EQ(s.table["workpiece"]["zeta_m"].value_or(0.0), 0.0025);
  s.set("pacing.mode", "\"realtime\"");
  EXPECT_EQ(s.pacing, "realtime");
  EXPECT_THROW(s.set("pacing.mode", "realtime"), ScenarioError);  // unquoted string
  EXPECT_THROW(s.set("bogus.key", "1"), ScenarioError);
  EXPECT_THROW(s.set("nodot", "1"), ScenarioError);
}

TEST(Scenario, TheTorqueLimitsComeFromTheCellsDeviceList) {
  const auto pagilla = Scenario::load(write_file("s_limits.toml", "[robot]\nmodel = \"pagilla\"\n"));
  EXPECT_EQ(pagilla.measure.torque_limit_nm, (std::vector<double>{245.0, 40.0}));
  const auto custom = Scenario::load(write_file(
      "s_limits2.toml", "[[devices.drive]]\nnode_id = 1\ntorque_limit_nm = 200.0\n[[devices.drive]]\nnode_id = 2\n"
                        "[control_model]\ntool_radius_m = 0.006\n"));
  EXPECT_EQ(custom.measure.torque_limit_nm, (std::vector<double>{200.0, 40.0}));
  EXPECT_NE(error_of("[[devices.drive]]\nnode_id = 1\n[[devices.drive]]\nnode_id = 1\n").find("already used"),
            std::string::npos);
}

// The margin over the drives' supervision bound that the plant serves on
// after the controller dies (docs/safety.md): 0.5 s unless set; never negative.
TEST(Scenario, ThePlantGraceMarginIsHalfASecondUnlessSetAndNeverNegative) {
  EXPECT_DOUBLE_EQ(Scenario::load(write_file("g1.toml", "[scenario]\nname = \"g\"\n")).plant_grace_margin_s, 0.5);
  EXPECT_DOUBLE_EQ(
      Scenario::load(write_file("g2.toml", "[scenario]\nplant_grace_margin_s = 0.25\n")).plant_grace_margin_s, 0.25);
  EXPECT_NE(error_of("[scenario]\nplant_grace_margin_s = -1\n").find("scenario.plant_grace_margin_s"),
            std::string::npos);
}
