#include "plant/ground_truth.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

std::string temp_path(const char* name) {
  return (std::string("/tmp/ground_truth_test_") + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

TEST(TruthCsvWriter, WritesTheHeaderAndEveryDecimatedRowInOrder) {
  const auto path = temp_path("rows.csv");
  std::string expected = TruthCsvWriter::header(2) + "\n";
  {
    TruthCsvWriter w(path, 2, 3);
    for (int i = 0; i < 3000; ++i) {
      TruthSample s;
      s.t_s = 1e-3 * i;
      s.q_rad = {0.1 * i, -0.2};
      s.contact_episodes = static_cast<std::uint64_t>(i);
      w.record(s);
      if (i % 3 == 0) expected += TruthCsvWriter::format(s, 2) + "\n";
    }
    w.close();
  }
  EXPECT_EQ(slurp(path), expected);
  ::unlink(path.c_str());
}

TEST(TruthCsvWriter, TheHeaderHasTheRobotsJoints) {
  EXPECT_EQ(TruthCsvWriter::header(2).rfind("t_s,q1_rad,q2_rad,qd1_rad_s,qd2_rad_s,tau1_command_nm,tau2_command_nm,"
                                            "tau1_nm,tau2_nm,tool_x_m,",
                                            0),
            0u);
  EXPECT_EQ(TruthCsvWriter::header(3).rfind("t_s,q1_rad,q2_rad,q3_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,", 0), 0u);
  TruthSample s;
  s.joints = 3;
  s.q_rad = {1.0, 2.0, 3.0};
  EXPECT_EQ(TruthCsvWriter::format(s, 3).rfind("0.000000,1,2,3,0,0,0,", 0), 0u) << TruthCsvWriter::format(s, 3);
}

TEST(TruthCsvWriter, TheDestructorWritesWhatIsQueued) {
  const auto path = temp_path("dtor.csv");
  {
    TruthCsvWriter w(path, 2);
    TruthSample s;
    s.t_s = 0.25;
    w.record(s);
  }
  const auto text = slurp(path);
  EXPECT_NE(text.find("\n0.250000,"), std::string::npos) << text;
  ::unlink(path.c_str());
}

TEST(TruthCsvWriter, AFailingWriteIsReportedByClose) {
  // /dev/full accepts the open and fails every write with ENOSPC.
  TruthCsvWriter w("/dev/full", 2);
  TruthSample s;
  for (int i = 0; i < 5000; ++i) w.record(s);
  try {
    w.close();
    FAIL() << "close() did not report the failed writes";
  } catch (const PlantError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST(TruthCsvWriter, NamesAPathItCannotOpen) {
  try {
    TruthCsvWriter w("/nonexistent-dir/truth.csv", 2);
    FAIL();
  } catch (const PlantError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/truth.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::plant
