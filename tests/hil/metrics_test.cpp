#include "hil/lib/metrics.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace hil::runner;

namespace {
std::string path_of(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_" + name)).string();
}

// A synthetic run: free until 1.0 s, contact at 1.0 s with a 100 N peak,
// one bounce at 1.1-1.15 s, constrained from 1.2 s to 3.0 s at 45 +/- 1 N.
void write_logs() {
  std::ofstream c(path_of("ctl.csv"));
  c << "k,t_s,phase,f_n_n,e_t_m,e_n_m,tau1_nm,tau2_nm,p1_hat,p2_hat,p3_hat,xi_hat,overrun\n";
  std::ofstream t(path_of("truth.csv"));
  t << "t_s,contact_normal_force_n\n";
  for (int k = 0; k < 1000; ++k) {
    const double ts = k * 0.004;
    std::string phase = ts < 1.0 ? "free" : ts < 1.2 ? "transition" : ts <= 3.0 ? "constrained" : "free";
    double f = 0.0;
    if (ts >= 1.0 && ts < 1.1) f = 100.0 * (1.0 - (ts - 1.0) / 0.1) + 10.0;
    else if (ts >= 1.15 && ts <= 3.0) f = 45.0 + ((k % 2) ? 1.0 : -1.0);
    c << k << "," << ts << "," << phase << "," << f << ",0.001,-0.002," << (k == 500 ? -300 : 10)
      << ",5,3.0,0.1,0.2," << -0.8 << "," << (k == 7 ? 1 : 0) << "\n";
    t << ts << "," << f << "\n";
  }
}
}  // namespace

TEST(Metrics, DefinitionsOnASyntheticRun) {
  write_logs();
  MeasureConfig cfg;
  cfg.f_nd_n = 45.0;
  const auto s = compute_summary(CsvTable::read(path_of("ctl.csv")), CsvTable::read(path_of("truth.csv")),
                                 std::nullopt, cfg);
  EXPECT_NEAR(s.first_contact_s, 1.0, 0.0041);
  EXPECT_NEAR(s.peak_normal_force_n, 110.0, 1e-9);           // truth
  EXPECT_NEAR(s.peak_measured_normal_force_n, 110.0, 1e-9);  // controller log
  EXPECT_EQ(s.bounces, 1);  // the 1.1-1.15 s gap; leaving at 3.0 s is not a bounce
  EXPECT_NEAR(s.force_mean_n, 45.0, 0.05);
  EXPECT_NEAR(s.force_rms_error_n, 1.0, 1e-9);
  EXPECT_NEAR(s.tangential_rms_error_m, 0.001, 1e-12);
  EXPECT_NEAR(s.normal_rms_error_m, 0.002, 1e-12);
  EXPECT_DOUBLE_EQ(s.max_abs_torque_nm[0], 300.0);
  EXPECT_DOUBLE_EQ(s.xi_estimate, -0.8);
  EXPECT_EQ(s.overruns, 1);
  EXPECT_EQ(s.cycles, 1000);
  EXPECT_NE(s.to_json().find("\"bounces\": 1"), std::string::npos);
}

TEST(Metrics, ABounceIsASeparationBeyondTheGapNotALightTouch) {
  // Contact from 1.0 s; at 1.2-1.3 s the force drops to 0.3 N while the tool
  // still touches (penetration 3 nm); at 1.5-1.6 s it leaves by 20 µm: one
  // bounce. Constrained from 1.0 s to 3.0 s.
  std::ofstream c(path_of("ctl_gap.csv"));
  c << "k,t_s,phase,f_n_n,e_t_m,e_n_m,tau1_nm,tau2_nm,p1_hat,p2_hat,p3_hat,xi_hat,overrun\n";
  std::ofstream t(path_of("truth_gap.csv"));
  t << "t_s,contact_normal_force_n,penetration_m\n";
  for (int k = 0; k < 1000; ++k) {
    const double ts = k * 0.004;
    const std::string phase = ts < 1.0 ? "free" : ts <= 3.0 ? "constrained" : "free";
    double f = 0.0, pen = -1e-3;
    if (ts >= 1.0 && ts <= 3.0) f = 45.0, pen = 4.5e-7;
    if (ts >= 1.2 && ts < 1.3) f = 0.3, pen = 3e-9;
    if (ts >= 1.5 && ts < 1.6) f = 0.0, pen = -2e-5;
    c << k << "," << ts << "," << phase << "," << f << ",0,0,0,0,3,0.1,0.2,0,0\n";
    t << ts << "," << f << "," << pen << "\n";
  }
  c.close();
  t.close();
  MeasureConfig cfg;
  cfg.f_nd_n = 45.0;
  auto s = compute_summary(CsvTable::read(path_of("ctl_gap.csv")), CsvTable::read(path_of("truth_gap.csv")),
                           std::nullopt, cfg);
  EXPECT_EQ(s.bounces, 1);
  cfg.bounce_gap_m = 5e-5;  // a 20 µm separation is below this gap
  s = compute_summary(CsvTable::read(path_of("ctl_gap.csv")), CsvTable::read(path_of("truth_gap.csv")),
                      std::nullopt, cfg);
  EXPECT_EQ(s.bounces, 0);
}

TEST(Metrics, MissingColumnIsNamed) {
  std::ofstream(path_of("bad.csv")) << "k,t_s\n0,0\n";
  std::ofstream(path_of("truth2.csv")) << "t_s,contact_normal_force_n\n0,0\n";
  try {
    compute_summary(CsvTable::read(path_of("bad.csv")), CsvTable::read(path_of("truth2.csv")),
                    std::nullopt, MeasureConfig{});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("phase"), std::string::npos);
  }
}
