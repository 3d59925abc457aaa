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

}  // namespace
}  // namespace hil::runner
