#include "hil/controller/cycle_log.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace hil::controller {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A two-joint cell whose law logs two signals.
CycleLogLayout two_joint_layout() { return CycleLogLayout{2, {{"f_n_n", 6}, {"e_t_m", 9}}}; }

TEST(CycleLogLayout, HeaderNamesTheJointsAndTheLawsSignalsInOrder) {
  EXPECT_EQ(two_joint_layout().header(),
            "k,t_s,phase,segment,q1_rad,q2_rad,dq1_rad_s,dq2_rad_s,f_n_n,e_t_m,tau1_nm,tau2_nm,compute_us,cycle_us,"
            "overrun,wall_s");
  EXPECT_EQ((CycleLogLayout{3, {}}.header()),
            "k,t_s,phase,segment,q1_rad,q2_rad,q3_rad,dq1_rad_s,dq2_rad_s,dq3_rad_s,tau1_nm,tau2_nm,tau3_nm,"
            "compute_us,cycle_us,overrun,wall_s");
}

TEST(CycleLogLayout, RowWritesEachSignalWithItsDigits) {
  CycleRecord r;
  r.k = 7;
  r.t_s = 0.028;
  r.phase = "free";
  r.segment = "c_to_d";
  r.joints = 2;
  r.q_rad = {0.1234567891, -1.5};
  r.qdot_rad_s = {0.0, 2.0};
  r.torque_nm = {1.23456789, -4.0};
  r.signal_count = 2;
  r.signals = {45.123456789, 0.00123456789123};
  r.compute_us = 1.5;
  r.cycle_us = 20.25;
  r.overrun = 1;
  r.wall_s = 0.5;
  EXPECT_EQ(two_joint_layout().format(r),
            "7,0.028000,free,c_to_d,0.123456789,-1.5,0,2,45.1235,0.00123456789,1.23457,-4,1.500,20.250,1,0.500000");
}

TEST(CycleLog, WritesEveryQueuedRowInOrderBehindTheHeader) {
  const std::string path = "/tmp/cycle_log_test_" + std::to_string(::getpid()) + ".csv";
  const CycleLogLayout layout = two_joint_layout();
  std::string expected = layout.header() + "\n";
  {
    CycleLog log(path, layout);
    for (long k = 0; k < 5000; ++k) {
      CycleRecord r;
      r.k = k;
      r.t_s = 0.004 * static_cast<double>(k);
      r.phase = k < 2500 ? "free" : "constrained";
      r.segment = "a_to_b";
      r.joints = 2;
      r.signal_count = 2;
      r.signals[0] = 45.0 + 1e-3 * static_cast<double>(k);
      r.overrun = k % 7 == 0;
      log.write(r);
      expected += layout.format(r) + "\n";
    }
    log.close();
    log.close();  // idempotent
  }
  EXPECT_EQ(slurp(path), expected);
  ::unlink(path.c_str());
}

TEST(CycleLog, AFailingWriteIsReportedByClose) {
  CycleLog log("/dev/full", two_joint_layout());
  CycleRecord r;
  for (int i = 0; i < 2000; ++i) log.write(r);
  try {
    log.close();
    FAIL() << "close() did not report the failed writes";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST(CycleLog, NoPathMeansNoLog) {
  CycleLog log("", two_joint_layout());
  CycleRecord r;
  log.write(r);
  EXPECT_NO_THROW(log.close());
}

}  // namespace
}  // namespace hil::controller
