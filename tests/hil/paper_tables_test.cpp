// hil/runner/paper_tables.hpp: Pagilla & Yu's Tables 1-2 from a sweep's
// cells, ours beside the paper's.
#include "hil/runner/paper_tables.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace hil::runner {
namespace {

std::string out_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_tables_" + name);
  std::filesystem::create_directories(d);
  return d.string();
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CellResult cell(const std::string& zeta, const std::string& law, std::map<std::string, std::string> metrics,
                std::map<std::string, std::string> extra = {}) {
  CellResult c;
  c.settings = {{"workpiece.zeta_m", zeta},
                {"trajectory.feed_speed_m_s", "0.07"},
                {"workpiece.rigidity", "\"normal\""},
                {"controller.law", "\"" + law + "\""}};
  c.settings.insert(extra.begin(), extra.end());
  c.metrics = std::move(metrics);
  c.ok = true;
  return c;
}

// A setting beyond the paper's grid (a one-valued sweep axis) is named in
// the heading, so a table run with the paper's sgn says so.
TEST(PaperTables, SettingsBeyondThePapersGridAreNamedInTheHeading) {
  const std::map<std::string, std::string> m = {{"peak_normal_force_n", "100"}, {"bounces", "1"}};
  const std::string dir = out_dir("extra");
  write_pagilla_tables({cell("0.005", "direct", m, {{"controller.sgn_boundary_rad_s", "0.0"}}),
                        cell("0.005", "transition", m, {{"controller.sgn_boundary_rad_s", "0.0"}})},
                       dir);
  for (const char* f : {"/table1.md", "/table2.md"}) {
    const std::string t = read(dir + f);
    EXPECT_NE(t.find("Run with settings beyond the defaults: `controller.sgn_boundary_rad_s` = 0.0."),
              std::string::npos)
        << t;
  }
  const std::string plain = out_dir("plain");
  write_pagilla_tables({cell("0.005", "direct", m), cell("0.005", "transition", m)}, plain);
  EXPECT_EQ(read(plain + "/table1.md").find("beyond the defaults"), std::string::npos);
}

// The tables compare the sensor's figures with the paper, and say so; the
// plant's truth follows for reference.
TEST(PaperTables, TheSensorsFiguresAreComparedWithThePaperAndTheTruthFollows) {
  const std::string dir = out_dir("sensor");
  write_pagilla_tables(
      {cell("0.005", "direct",
            {{"peak_sensor_normal_force_n", "46.2"}, {"bounces_sensor", "0"}, {"peak_normal_force_n", "848.4"},
             {"bounces", "2"}}),
       cell("0.005", "transition",
            {{"peak_sensor_normal_force_n", "47.9"}, {"bounces_sensor", "1"}, {"peak_normal_force_n", "390.9"},
             {"bounces", "1"}})},
      dir);
  const std::string t1 = read(dir + "/table1.md"), t2 = read(dir + "/table2.md");
  EXPECT_NE(t1.find("# Table 1: peak normal force [N], as the sensor shows it"), std::string::npos) << t1;
  EXPECT_NE(t1.find("ours are what the F/T sensor shows: `peak_sensor_normal_force_n`"), std::string::npos) << t1;
  // ζ = 5 mm, v = 0.07 normal: ours (sensor), then the paper's 282.8 / 67.9.
  const auto sensor_row = t1.find("| 5.0 | **not run / not run** (293.8 / 101.3) | **46.2 / 47.9** (282.8 / 67.9) |");
  const auto truth_head = t1.find("## Ground truth (plant), for reference");
  const auto truth_row = t1.find("**848.4 / 390.9** (282.8 / 67.9)");
  ASSERT_NE(sensor_row, std::string::npos) << t1;
  ASSERT_NE(truth_head, std::string::npos) << t1;
  ASSERT_NE(truth_row, std::string::npos) << t1;
  EXPECT_LT(sensor_row, truth_head);
  EXPECT_LT(truth_head, truth_row);
  // The sensor shows transition control no lower here: named as a difference.
  EXPECT_NE(t1.find("transition control does not lower peak_sensor_normal_force_n here (46.2 vs 47.9)"),
            std::string::npos)
      << t1;
  EXPECT_NE(t2.find("| 5.0 | **not run / not run** (4-15 / 1) | **0 / 1** (4 / 0) |"), std::string::npos) << t2;
  EXPECT_NE(t2.find("**2 / 1** (4 / 0)"), std::string::npos) << t2;
}

// A force 0.5 N lower in 43.9 N (1 %) is no difference; 10 % lower is; a
// count one lower is.
TEST(PaperTables, AForceLowerByLessThanFivePercentIsNotCalledLower) {
  const std::string dir = out_dir("margin");
  write_pagilla_tables({cell("0.0025", "direct", {{"peak_sensor_normal_force_n", "43.9"}, {"bounces_sensor", "2"}}),
                        cell("0.0025", "transition", {{"peak_sensor_normal_force_n", "43.4"}, {"bounces_sensor", "1"}}),
                        cell("0.005", "direct", {{"peak_sensor_normal_force_n", "60.0"}, {"bounces_sensor", "1"}}),
                        cell("0.005", "transition", {{"peak_sensor_normal_force_n", "54.0"}, {"bounces_sensor", "1"}})},
                       dir);
  const std::string t1 = read(dir + "/table1.md"), t2 = read(dir + "/table2.md");
  EXPECT_NE(t1.find("ζ = 2.5 mm, v=0.07 normal: transition control does not lower peak_sensor_normal_force_n here "
                    "(43.9 vs 43.4, less than 5 % apart)"),
            std::string::npos)
      << t1;
  EXPECT_EQ(t1.find("ζ = 5.0 mm, v=0.07 normal: transition control does not lower"), std::string::npos) << t1;
  EXPECT_EQ(t2.find("ζ = 2.5 mm, v=0.07 normal: transition control does not lower"), std::string::npos) << t2;
  EXPECT_NE(t2.find("ζ = 5.0 mm, v=0.07 normal: transition control does not lower bounces_sensor here (1 vs 1)"),
            std::string::npos)
      << t2;
}

}  // namespace
}  // namespace hil::runner
