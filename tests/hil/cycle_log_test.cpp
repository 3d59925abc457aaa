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

TEST(CycleLog, WritesEveryQueuedRowInOrderBehindTheHeader) {
  const std::string path = "/tmp/cycle_log_test_" + std::to_string(::getpid()) + ".csv";
  std::string expected = std::string(CycleLog::header()) + "\n";
  {
    CycleLog log(path);
    for (long k = 0; k < 5000; ++k) {
      CycleRecord r;
      r.k = k;
      r.t_s = 0.004 * static_cast<double>(k);
      r.phase = k < 2500 ? "free" : "constrained";
      r.segment = "a_to_b";
      r.f_n_n = 45.0 + 1e-3 * static_cast<double>(k);
      r.overrun = k % 7 == 0;
      log.write(r);
      expected += CycleLog::format(r) + "\n";
    }
    log.close();
    log.close();  // idempotent
  }
  EXPECT_EQ(slurp(path), expected);
  ::unlink(path.c_str());
}

TEST(CycleLog, AFailingWriteIsReportedByClose) {
  CycleLog log("/dev/full");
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
  CycleLog log("");
  CycleRecord r;
  log.write(r);
  EXPECT_NO_THROW(log.close());
}

}  // namespace
}  // namespace hil::controller
