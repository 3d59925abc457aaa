#include "tools/ft-emu/wrench_script.hpp"

#include <gtest/gtest.h>

#include "drivers/ati/ati_error.hpp"

using namespace hil::ati;

TEST(FtEmuWrenchScript, InterpolatesLinearlyAndHoldsTheEnds) {
  const auto s = WrenchScript::parse(
      "# ramp\n"
      "t_s,fx,fy,fz,tx,ty,tz\n"
      "0.0, 0, 0, 0, 0, 0, 0\n"
      "1.0, 10, -20, 30, 1, -2, 3\n"
      "\n"
      "3.0, 10, -20, 30, 1, -2, 3\n");
  ASSERT_EQ(s.points().size(), 3u);
  EXPECT_DOUBLE_EQ(s.at(0.25).force_n.x(), 2.5);
  EXPECT_DOUBLE_EQ(s.at(0.5).force_n.y(), -10.0);
  EXPECT_DOUBLE_EQ(s.at(0.5).torque_nm.z(), 1.5);
  EXPECT_DOUBLE_EQ(s.at(-1.0).force_n.z(), 0.0);
  EXPECT_DOUBLE_EQ(s.at(2.0).force_n.z(), 30.0);
  EXPECT_DOUBLE_EQ(s.at(99.0).torque_nm.y(), -2.0);
}

TEST(FtEmuWrenchScript, BadRowsAreRefusedWithTheLine) {
  try {
    WrenchScript::parse("0,1,2,3,4,5,6\n0.5,1,2,x,4,5,6\n", "f.csv");
    FAIL() << "no throw";
  } catch (const AtiConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("f.csv:2: 'x' is not a number"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WrenchScript::parse("0,1,2,3\n"), AtiConfigError);
  EXPECT_THROW(WrenchScript::parse("1,0,0,0,0,0,0\n0.5,0,0,0,0,0,0\n"), AtiConfigError);  // time goes back
  EXPECT_THROW(WrenchScript::parse("# nothing\n"), AtiConfigError);
  EXPECT_THROW(WrenchScript::load("/nonexistent/ft.csv"), AtiConfigError);
}

TEST(FtEmuWrenchScript, ConstantWrenchParses) {
  const auto w = parse_wrench("1, -2.5, 3e2, 0, 0.125, -6");
  EXPECT_DOUBLE_EQ(w.force_n.z(), 300.0);
  EXPECT_DOUBLE_EQ(w.torque_nm.y(), 0.125);
  EXPECT_THROW(parse_wrench("1,2,3"), AtiConfigError);
  EXPECT_THROW(parse_wrench("1,2,3,4,5,z"), AtiConfigError);
}
