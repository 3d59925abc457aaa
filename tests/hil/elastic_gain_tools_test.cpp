// The elastic-joint cell's gain preconditions as `hil gains` and `hil run`
// use them (hil/runner/elastic_gain_tools.hpp): A's eigenvalues per motion
// against the closed forms, the map's cells where Eq. 37–38 put them, the
// refusal of `hil run` (without and with --force), and the CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <unistd.h>

#include <toml++/toml.h>

#include "control/control_error.hpp"
#include "drivers/cell/device_list.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/controller/elastic_law_config.hpp"
#include "hil/runner/elastic_gain_tools.hpp"
#include "hil/runner/run_steps.hpp"

namespace {
using hil::control::Complex;
using hil::control::CuttingMotion;
using hil::controller::ElasticCellConfig;
using namespace hil::runner;

const std::string kStable = std::string(HIL_SOURCE_DIR) + "/tests/hil/elastic_gains_stable.toml";
const std::string kUnstable = std::string(HIL_SOURCE_DIR) + "/tests/hil/elastic_gains_unstable.toml";

// c_A δ̄ cos α with the paper's values: 2.2222e5 · 0.009 · cos 30°.
const double kThreshold = 2.2222e5 * 0.009 * std::cos(M_PI / 6.0);

/// The roots of b s² + d s + k.
std::array<Complex, 2> roots(double b, double d, double k) {
  const Complex disc = std::sqrt(Complex(d * d - 4.0 * b * k, 0.0));
  return {(-d + disc) / (2.0 * b), (-d - disc) / (2.0 * b)};
}

bool contains(const MotionEigenvalues& m, const Complex& l, bool impedance) {
  for (std::size_t i = 0; i < 8; ++i)
    if (m.impedance[i] == impedance && std::abs(m.eigenvalues[i] - l) < 1e-6 * (1.0 + std::abs(l))) return true;
  return false;
}

ElasticCellConfig with_d_m(double d) {
  ElasticCellConfig c;
  c.law.impedance.d_m_n_s_m.setConstant(d);
  return c;
}

TEST(ElasticGainTable, Table5IsStableAndItsEigenvaluesAreTheClosedForms) {
  const ElasticCellConfig cfg;  // Table 5, K_D = 400, K_P = 40 000, δ̄ = 9 mm
  const auto t = compute_gain_table(cfg);
  EXPECT_NEAR(t.damping_threshold_n_s_m, kThreshold, 1e-9);
  EXPECT_NEAR(t.damping_threshold_n_s_m, 1732.03, 0.01);
  EXPECT_TRUE(t.report.stable);
  EXPECT_NEAR(t.report.max_real_part, -4.78, 0.005);
  ASSERT_EQ(t.motions[0].motion, CuttingMotion::kConcordant);
  ASSERT_EQ(t.motions[1].motion, CuttingMotion::kDiscordant);
  // Equal gains of both axes: C_A (rank one, eigenvalue ±c_A δ̄ cos α) adds
  // its eigenvalue to D_m along one direction, nothing along the other.
  for (const auto& m : t.motions) {
    const double sign = m.motion == CuttingMotion::kConcordant ? 1.0 : -1.0;
    for (const Complex& l : roots(10.0, 2500.0 + sign * kThreshold, 20000.0)) EXPECT_TRUE(contains(m, l, true)) << l;
    for (const Complex& l : roots(10.0, 2500.0, 20000.0)) EXPECT_TRUE(contains(m, l, true)) << l;
    for (std::size_t i = 4; i < 8; ++i) {  // A2: the critically damped rotor loops, s = −200 (Eq. 32)
      EXPECT_FALSE(m.impedance[i]);
      EXPECT_NEAR(m.eigenvalues[i].real(), -200.0, 0.01);
    }
    EXPECT_LT(m.max_real_part, 0.0);
    EXPECT_EQ(m.beta_rad, 0.0);  // every β is the same with equal gains
  }
  EXPECT_EQ(t.report.checks.size(), 8u);
  for (const auto& c : t.report.checks) EXPECT_TRUE(c.ok);
}

TEST(ElasticGainTable, TooLittleDampingIsUnstableInDiscordantMotion) {
  const auto t = compute_gain_table(with_d_m(1500.0));
  EXPECT_FALSE(t.report.stable);
  const auto expected = roots(10.0, 1500.0 - kThreshold, 20000.0);  // 11.6 ± 43.2i
  EXPECT_NEAR(expected[0].real(), 11.60, 0.01);
  EXPECT_NEAR(std::abs(expected[0].imag()), 43.19, 0.01);
  EXPECT_NEAR(t.report.max_real_part, expected[0].real(), 1e-6);
  EXPECT_EQ(t.report.worst_motion, CuttingMotion::kDiscordant);
  EXPECT_TRUE(contains(t.motions[1], expected[0], true));
  EXPECT_TRUE(contains(t.motions[1], expected[1], true));
  EXPECT_LT(t.motions[0].max_real_part, 0.0);  // concordant motion adds damping
  for (const auto& c : t.report.checks) EXPECT_EQ(c.ok, c.motion == CuttingMotion::kConcordant) << c.equation;
  const std::string text = gain_table_text(ElasticCellConfig{}, compute_gain_table(ElasticCellConfig{}));
  EXPECT_EQ(text.substr(text.rfind("stable: ")), compute_gain_table(ElasticCellConfig{}).report.verdict() + "\n");
}

TEST(ElasticGainMap, CellsAreWhereEq37And38PutThem) {
  GainMapOptions opt;
  opt.x = {"d_m_x", 1000.0, 4000.0, 31};
  opt.y = {"d_m_y", 1000.0, 4000.0, 31};
  const auto map = compute_gain_map(ElasticCellConfig{}, opt);
  ASSERT_EQ(map.cells.size(), 31u * 31u);
  int stable = 0;
  for (const auto& c : map.cells) {
    // Eq. 37 constrains D_m,x, Eq. 38 D_m,y, each against c_A δ̄ cos α.
    EXPECT_EQ(c.eq37_ok, c.x > kThreshold) << c.x << ", " << c.y;
    EXPECT_EQ(c.eq38_ok, c.y > kThreshold) << c.x << ", " << c.y;
    if (!(c.eq37_ok && c.eq38_ok)) {
      EXPECT_FALSE(c.stable) << c.x << ", " << c.y;
      EXPECT_GT(c.max_real_part, 0.0);
      EXPECT_EQ(c.worst_motion, CuttingMotion::kDiscordant);
    }
    // Well inside both: stable (unequal axes need a margin, see below).
    if (c.x >= 2000.0 && c.y >= 2000.0) {
      EXPECT_TRUE(c.stable) << c.x << ", " << c.y;
    }
    stable += c.stable;
  }
  EXPECT_EQ(stable, map.stable_cells);
  // Eq. 37–38 check four directions only: with D_m,x >> D_m,y the feed
  // direction between the axes needs D_m,y above c_A δ̄ (1 + cos α) / 2 =
  // 1866 N·s/m, not 1732: (4000, 1800) meets both closed forms and is unstable.
  const auto& corner = map.cells[static_cast<std::size_t>(8 * 31 + 30)];
  ASSERT_DOUBLE_EQ(corner.x, 4000.0);
  ASSERT_DOUBLE_EQ(corner.y, 1800.0);
  EXPECT_TRUE(corner.eq37_ok && corner.eq38_ok);
  EXPECT_FALSE(corner.stable);
  EXPECT_GT(2.2222e5 * 0.009 * (1.0 + std::cos(M_PI / 6.0)) / 2.0, 1800.0);
  // The CSV: the keys as headers, one row per cell.
  const std::string csv = gain_map_csv(map);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "d_m_x,d_m_y,stable,eq37_ok,eq38_ok,max_real_part_1_s,worst_motion");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 31 * 31 + 1);
}

TEST(ElasticGainMap, StabilityIsSetByDampingAlone) {
  GainMapOptions opt;  // d_m (both axes) x k_m (both axes): the paper's conclusion
  opt.x = {"d_m", 1000.0, 3000.0, 21};
  opt.y = {"k_m", 5000.0, 40000.0, 8};
  const auto map = compute_gain_map(ElasticCellConfig{}, opt);
  for (const auto& c : map.cells) EXPECT_EQ(c.stable, c.x > kThreshold) << c.x << ", " << c.y;
  EXPECT_EQ(map.stable_cells, 8 * 13);  // d_m = 1800..3000 of the 21 values, every k_m
}

TEST(ElasticGainMap, RefusesBadAxes) {
  GainMapOptions opt;
  opt.x.key = "d_q";
  EXPECT_THROW(compute_gain_map(ElasticCellConfig{}, opt), hil::control::ConfigError);
  opt = GainMapOptions{};
  opt.x.steps = 1;
  EXPECT_THROW(compute_gain_map(ElasticCellConfig{}, opt), hil::control::ConfigError);
  opt = GainMapOptions{};
  opt.y = {"d_m", 100.0, 50.0, 5};
  EXPECT_THROW(compute_gain_map(ElasticCellConfig{}, opt), hil::control::ConfigError);
  opt = GainMapOptions{};
  opt.x = {"d_m", -100.0, 500.0, 5};  // a gain the preconditions refuse (<= 0)
  EXPECT_THROW(compute_gain_map(ElasticCellConfig{}, opt), hil::control::ConfigError);
  EXPECT_EQ(with_gain(ElasticCellConfig{}, "alpha_deg", 45.0).process.alpha_rad, M_PI / 4.0);
  EXPECT_EQ(with_gain(ElasticCellConfig{}, "k_m_y", 3.0).law.impedance.k_m_n_m[1], 3.0);
  EXPECT_EQ(with_gain(ElasticCellConfig{}, "k_m_y", 3.0).law.impedance.k_m_n_m[0], 20000.0);
}

// ---- hil run's refusal ----------------------------------------------------

Scenario scenario_of(const std::string& path) {  // without Scenario::load's device list (the plant side's)
  Scenario s;
  s.path = path;
  s.table = toml::parse_file(path);
  return s;
}

TEST(ElasticGainRefusal, HilRunRefusesUnstableGainsNamingTheEigenvalueAndTheFix) {
  RunOptions opt;
  const std::string msg = gain_precondition_refusal(opt, scenario_of(kUnstable));
  ASSERT_FALSE(msg.empty());
  for (const char* part : {"elastic_gains_unstable.toml: the gains violate the preconditions",
                           "eigenvalue 11.6 + 43.19i 1/s of A", "discordant motion",
                           "Eq. 37 (x, discordant, beta = -30.0 deg) violated", "Eq. 38 (y, discordant",
                           "it needs D_m,x = 1500 > c_A * depth * cos(alpha) = 1732.0 N·s/m",
                           "raise controller.d_m_n_s_m (now [1500, 1500]) above 1732.0 N·s/m",
                           "controller.depth_max_m", "Pass --force to run anyway"})
    EXPECT_NE(msg.find(part), std::string::npos) << part << "\n" << msg;
  EXPECT_EQ(msg, gain_refusal(hil::controller::load_elastic_cell_config(kUnstable), kUnstable));
  // --force: the run goes on (the refusal becomes a warning).
  opt.force = true;
  EXPECT_EQ(gain_precondition_refusal(opt, scenario_of(kUnstable)), "");
  // Stable gains and other cells: nothing to refuse.
  opt.force = false;
  EXPECT_EQ(gain_precondition_refusal(opt, scenario_of(kStable)), "");
  EXPECT_EQ(gain_precondition_refusal(opt, scenario_of(std::string(HIL_SOURCE_DIR) + "/hil/scenarios/fivebar_simulation.toml")), "");
  // A bad controller section of the cell: the reader's error.
  Scenario bad = scenario_of(kStable);
  bad.table["controller"].as_table()->insert_or_assign("d_m", 1.0);
  EXPECT_THROW(gain_precondition_refusal(opt, bad), hil::controller::ControllerConfigError);
}

TEST(ElasticGainRefusal, UnequalAxesThatPassTheClosedFormsGetTheirOwnAdvice) {
  ElasticCellConfig c;
  c.law.impedance.d_m_n_s_m = hil::control::Vector2(4000.0, 1800.0);
  const std::string msg = gain_refusal(c, "x.toml");
  EXPECT_NE(msg.find("Eq. 37-38 hold, but A is unstable at another feed direction"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
  EXPECT_EQ(gain_refusal(ElasticCellConfig{}, "x.toml"), "");
}

// ---- the CLI --------------------------------------------------------------

std::string last_line(const std::string& text) {
  std::string last;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) last = line;
  return last;
}

hil::process::RunResult hil_run(std::vector<std::string> args) {
  args.insert(args.begin(), std::string(HIL_BIN_DIR) + "/hil");
  return hil::process::run(args, std::chrono::seconds(60));
}

TEST(HilGainsCli, StableGainsExitZeroWithTheTableAndTheVerdict) {
  const auto r = hil_run({"gains", kStable});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(last_line(r.output).rfind("stable: yes (max real part -4.78 1/s", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("motion       beta_deg block       re_1_s       im_1_s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("discordant        0.0 A1         -38.398       22.925"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Eq. 37-38 need D_m > c_A * depth * cos(alpha) = 1732.0 N·s/m"), std::string::npos);
  EXPECT_NE(r.output.find("F_d = 40.0 N, F_td = 34.6 N, F_nd = 20.0 N (Eq. 42)"), std::string::npos);
}

TEST(HilGainsCli, UnstableGainsExitOneNamingTheEigenvalue) {
  const auto r = hil_run({"gains", kUnstable});
  ASSERT_EQ(r.status, 1) << r.output;
  const std::string last = last_line(r.output);
  EXPECT_EQ(last.rfind("stable: no (max real part 11.6 1/s: eigenvalue 11.6 + 43.19i, discordant motion", 0), 0u)
      << last;
  EXPECT_NE(last.find("Eq. 37 violated (discordant, beta = -30.0 deg)"), std::string::npos) << last;
  EXPECT_NE(r.output.find("discordant        0.0 A1          11.602        43.19"), std::string::npos) << r.output;
}

TEST(HilGainsCli, BadInputExitsTwo) {
  auto r = hil_run({"gains", std::string(HIL_SOURCE_DIR) + "/hil/scenarios/fivebar_simulation.toml"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("is not the elastic-joint cell"), std::string::npos) << r.output;
  const auto dir = std::filesystem::temp_directory_path() / ("elastic_gains_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "typo.toml") << "[robot]\nmodel = \"elastic2link\"\n[controller]\nd_m_n_s = [1, 1]\n";
  r = hil_run({"gains", (dir / "typo.toml").string()});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("controller.d_m_n_s: unknown key; did you mean d_m_n_s_m?"), std::string::npos) << r.output;
  r = hil_run({"gains", kStable, "--map", "--map-x", "d_q", "--out", dir.string(), "--no-plot"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("map key \"d_q\" is not one of"), std::string::npos) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(HilGainsCli, MapWritesTheCsvWithTheCellsOfEq37And38) {
  const auto out = std::filesystem::temp_directory_path() / ("elastic_gain_map_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const auto r = hil_run({"gains", kUnstable, "--map", "--map-x", "d_m_x", "--x-range", "1000", "3000", "--x-steps",
                          "11", "--map-y", "d_m_y", "--y-range", "1000", "3000", "--y-steps", "11", "--out",
                          out.string(), "--no-plot"});
  ASSERT_EQ(r.status, 1) << r.output;  // the verdict is the scenario's own gains'
  EXPECT_EQ(last_line(r.output).rfind("stable: no", 0), 0u) << r.output;
  std::ifstream csv(out / "gain_map.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "d_m_x,d_m_y,stable,eq37_ok,eq38_ok,max_real_part_1_s,worst_motion");
  int rows = 0, stable = 0;
  while (std::getline(csv, line)) {
    double x = 0, y = 0;
    int st = 0, e37 = 0, e38 = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%d,%d,%d", &x, &y, &st, &e37, &e38), 5) << line;
    EXPECT_EQ(e37 == 1, x > kThreshold) << line;
    EXPECT_EQ(e38 == 1, y > kThreshold) << line;
    if (x < kThreshold || y < kThreshold) {
      EXPECT_EQ(st, 0) << line;
    }
    if (x >= 2000.0 && y >= 2000.0) {
      EXPECT_EQ(st, 1) << line;
    }
    ++rows;
    stable += st;
  }
  EXPECT_EQ(rows, 121);
  EXPECT_EQ(stable, 7 * 7) << "x, y in 1800..3000: 7 x 7 cells";
  std::filesystem::remove_all(out);
}

TEST(HilGainsCli, HilRunRefusesTheUnstableFileBeforeAnyProcessStarts) {
  const auto out = std::filesystem::temp_directory_path() / ("elastic_run_refused_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const auto r = hil_run({"run", kUnstable, "--bus", "loopback", "--out", out.string(), "--no-report", "--no-progress"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out / "truth.csv"));
  EXPECT_FALSE(std::filesystem::exists(out / "controller.csv"));
  const auto models = hil::cell::known_robot_models();
  if (std::find(models.begin(), models.end(), "elastic2link") == models.end()) {
    // Until the plant side adds the robot, the scenario stops at its device list.
    EXPECT_NE(r.output.find("\"elastic2link\" is not a known robot"), std::string::npos) << r.output;
  } else {
    EXPECT_NE(r.output.find("the gains violate the preconditions"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("Pass --force to run anyway"), std::string::npos) << r.output;
  }
  std::filesystem::remove_all(out);
}

TEST(HilGainsCli, HelpExplainsEveryOption) {
  const auto r = hil_run({"gains", "--help"});
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* opt : {"--map", "--map-x", "--x-range", "--x-steps", "--map-y", "--y-range", "--y-steps", "--out",
                          "--no-plot", "d_m_x", "Exit 0 stable, 1 unstable, 2 bad input"})
    EXPECT_NE(r.output.find(opt), std::string::npos) << opt << "\n" << r.output;
  const auto run = hil_run({"run", "--help"});
  EXPECT_NE(run.output.find("--force"), std::string::npos) << run.output;
}

}  // namespace
