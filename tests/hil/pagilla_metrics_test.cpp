// The Pagilla cell's summary keys (hil/lib/metrics.hpp): p̂ at A and the
// figures as the sensor shows them, on small hand-made logs.
#include "hil/lib/metrics.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace hil::runner;

namespace {

std::string path_of(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_pagilla_" + name)).string();
}

TEST(PagillaMetrics, PHatAtAIsTheEstimateWhenTheFeedStarts) {
  const std::vector<std::string> segment = {"home_to_d", "approach_da", "approach_da", "feed_ab", "feed_ab"};
  const std::vector<double> p1 = {1.0, 1.2, 1.4, 1.5, 1.5}, p2 = {0.1, 0.11, 0.12, 0.13, 0.14},
                            p3 = {0.1, 0.09, 0.08, 0.07, 0.06};
  const auto a = p_hat_at_a(segment, {p1, p2, p3});
  EXPECT_DOUBLE_EQ(a[0], 1.5);
  EXPECT_DOUBLE_EQ(a[1], 0.13);
  EXPECT_DOUBLE_EQ(a[2], 0.07);
  // A never reached: the last cycle's; no cycles: zeros.
  const std::vector<std::string> free_only = {"free_motion_lap", "home_to_d"};
  const std::vector<double> q1 = {1.0, 2.0}, q2 = {0.1, 0.2}, q3 = {0.3, 0.4};
  EXPECT_DOUBLE_EQ(p_hat_at_a(free_only, {q1, q2, q3})[1], 0.2);
  EXPECT_DOUBLE_EQ(p_hat_at_a({}, {q1, q2, q3})[0], 0.0);
}

TEST(PagillaMetrics, PHatAtAIsInTheSummary) {
  std::ofstream c(path_of("ctl_a.csv"));
  c << "k,t_s,phase,segment,f_n_n,e_t_m,e_n_m,tau1_nm,tau2_nm,p1_hat,p2_hat,p3_hat,xi_hat\n"
    << "0,0.000,free,approach_da,0,0,0,0,0,1.0,0.1,0.1,0\n"
    << "1,0.004,free,feed_ab,0,0,0,0,0,2.8,0.15,0.19,0\n"
    << "2,0.008,constrained,feed_ab,45,0,0,0,0,2.8,0.15,0.19,0\n"
    << "3,0.012,free,retreat_bc,0,0,0,0,0,2.9,0.16,0.2,0\n";
  c.close();
  std::ofstream(path_of("truth_a.csv")) << "t_s,contact_normal_force_n\n0,0\n0.004,0\n0.008,45\n0.012,0\n";
  const auto s = compute_summary(CsvTable::read(path_of("ctl_a.csv")), CsvTable::read(path_of("truth_a.csv")),
                                 std::nullopt, MeasureConfig{});
  EXPECT_DOUBLE_EQ(s.p_hat_at_a[0], 2.8);
  EXPECT_DOUBLE_EQ(s.p_hat_final[0], 2.9);
  EXPECT_NE(s.to_json().find("\"p_hat_at_a\": [2.8, 0.15, 0.19]"), std::string::npos) << s.to_json();
}

// Sensor samples every 4 ms (t = 0.004 k), hand-made: a 30 N impact sample,
// a dip to 0.3 N (lost: below 0.5 N), 1.0 N (not back: below 2 N), 3 N
// (back above 2 N), a dip to 0.2 N (lost), then 45 N; the last loss at
// 0.048 s comes at the end of the constrained phase and is not a bounce.
TEST(PagillaMetrics, SensorFiguresAreThePeakAndTheLossesOfTheSampledForce) {
  const std::vector<double> f = {0.0, 0.1, 30.0, 0.3, 0.1, 1.0, 3.0, 0.2, 6.0, 45.0, 45.0, 45.0, 0.0, 0.0};
  std::vector<double> t;
  for (std::size_t k = 0; k < f.size(); ++k) t.push_back(0.004 * static_cast<double>(k));
  MeasureConfig cfg;  // contact_on_n 2 N, contact_off_n 0.5 N
  // Losses at 0.012 s and 0.028 s; the one at 0.048 s is not before the end.
  const SensorFigures s = sensor_figures(t, f, 0.004, 0.040, 0.048, cfg);
  EXPECT_DOUBLE_EQ(s.peak_normal_force_n, 45.0);
  EXPECT_EQ(s.bounces, 2);
  // The impact window alone: the 30 N sample.
  EXPECT_DOUBLE_EQ(sensor_figures(t, f, 0.004, 0.020, 0.048, cfg).peak_normal_force_n, 30.0);
  // Past the end of the run all three losses count.
  EXPECT_EQ(sensor_figures(t, f, 0.0, 1.0, 1.0, cfg).bounces, 3);
}

// A 2 s surface-following log at 4 ms (free to 0.4 s, constrained to
// 1.8 s, free again) whose controller read f_n = sensed(k) at cycle k, and a
// truth with `truth_header` whose rows truth_rows(out, k, t_s, f_n) writes;
// its summary at f_nd = 45 N.
template <typename Sensed, typename TruthRows>
Summary summary_of_run(const std::string& name, const std::string& truth_header, Sensed sensed,
                       TruthRows truth_rows) {
  std::ofstream c(path_of("ctl_" + name + ".csv"));
  c << "k,t_s,phase,segment,f_n_n,e_t_m,e_n_m,tau1_nm,tau2_nm,p1_hat,p2_hat,p3_hat,xi_hat\n";
  std::ofstream t(path_of("truth_" + name + ".csv"));
  t << truth_header << "\n";
  for (int k = 0; k < 500; ++k) {
    const double ts = 0.004 * k;
    const std::string phase = ts < 0.4 ? "free" : ts <= 1.8 ? "constrained" : "free";
    const double fn = ts < 0.4 || ts > 1.8 ? 0.0 : sensed(k);
    c << k << "," << ts << "," << phase << ",feed_ab," << fn << ",0,0,0,0,1,0.1,0.1,0\n";
    truth_rows(t, k, ts, fn);
  }
  c.close();
  t.close();
  MeasureConfig cfg;
  cfg.f_nd_n = 45.0;
  return compute_summary(CsvTable::read(path_of("ctl_" + name + ".csv")),
                         CsvTable::read(path_of("truth_" + name + ".csv")), std::nullopt, cfg);
}

// The truth sees an 800 N impact between two sensor samples and a 0.1 ms
// separation the samples miss; the summary keeps both views.
TEST(PagillaMetrics, TheSummaryKeepsTheTruthAndWhatTheSensorShows) {
  const auto s = summary_of_run(
      "s", "t_s,contact_normal_force_n,penetration_m", [](int k) { return k == 101 ? 46.0 : 45.0; },
      [](std::ofstream& t, int k, double ts, double sensed) {
        // Truth at 1 ms: the impact at 0.4005 s, a 20 µm lift-off at 0.6 s for 1 ms.
        for (int j = 0; j < 4; ++j) {
          double fn = sensed, pen = sensed > 0 ? 4e-7 : -1e-3;
          if (k == 100 && j == 1) fn = 800.0;
          if (k == 150 && j == 2) fn = 0.0, pen = -2e-5;
          t << ts + 0.001 * j << "," << fn << "," << pen << "\n";
        }
      });
  EXPECT_DOUBLE_EQ(s.peak_normal_force_n, 800.0);
  EXPECT_EQ(s.bounces, 1);
  EXPECT_DOUBLE_EQ(s.peak_sensor_normal_force_n, 46.0);
  EXPECT_DOUBLE_EQ(s.peak_measured_normal_force_n, 46.0);
  EXPECT_EQ(s.bounces_sensor, 0);
  const std::string json = s.to_json();
  EXPECT_NE(json.find("\"peak_sensor_normal_force_n\": 46"), std::string::npos) << json;
  EXPECT_NE(json.find("\"bounces_sensor\": 0"), std::string::npos) << json;
}

// With the truth's sensor_normal_force_n (every 0.5 ms output of the sensor)
// the sensor figures come from that stream: a 120 N output and a 1 ms loss
// between two controller samples are seen there, not in the 4 ms log.
TEST(PagillaMetrics, SensorFiguresComeFromTheSensorsOwnStreamWhereTheTruthHasIt) {
  const auto s = summary_of_run(
      "stream", "t_s,contact_normal_force_n,penetration_m,sensor_normal_force_n", [](int) { return 45.0; },
      [](std::ofstream& t, int k, double ts, double sensed) {
        for (int j = 0; j < 8; ++j) {  // 0.5 ms rows
          double stream = sensed;
          if (k == 100 && j == 3) stream = 120.0;
          if (k == 150 && (j == 2 || j == 3)) stream = 0.1;
          t << ts + 0.0005 * j << "," << sensed << "," << (sensed > 0 ? 4e-7 : -1e-3) << "," << stream << "\n";
        }
      });
  EXPECT_DOUBLE_EQ(s.peak_sensor_normal_force_n, 120.0);
  EXPECT_DOUBLE_EQ(s.peak_measured_normal_force_n, 45.0);
  EXPECT_EQ(s.bounces_sensor, 1);
  EXPECT_EQ(s.bounces, 0);
}

}  // namespace
