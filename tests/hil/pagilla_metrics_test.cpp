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

}  // namespace
