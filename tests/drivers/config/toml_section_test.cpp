#include "drivers/config/toml_section.hpp"

#include <gtest/gtest.h>

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <toml++/toml.h>

namespace hil::config {
namespace {

// The caller's exception type: the reader throws what it is given.
struct TestError : std::runtime_error {
  explicit TestError(const std::string& m) : std::runtime_error(m) {}
};
using Section = TomlSection<TestError>;

// The message of the TestError `f` throws ("" if it throws none).
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const TestError& e) {
    return e.what();
  }
  return "";
}

// The parsed document of `text`.
toml::table doc(const std::string& text) { return toml::parse(text); }

TEST(TomlSection, UnknownDeclaredKeyIsRejectedWithTheNearestKnownKey) {
  const auto root = doc("[plant]\nstep_ss = 1e-4\n");
  EXPECT_EQ(error_of([&] { Section(root, "plant", "s.toml", {"step_s", "truth_period_s"}); }),
            "s.toml: plant.step_ss: unknown key; did you mean step_s?");
}

TEST(TomlSection, UnknownKeyFarFromEveryKnownKeyListsThemAll) {
  const auto root = doc("[plant]\nwhatever = 1\n");
  EXPECT_EQ(error_of([&] { Section(root, "plant", "s.toml", {"step_s", "truth_period_s"}); }),
            "s.toml: plant.whatever: unknown key (known: step_s truth_period_s)");
}

TEST(TomlSection, StrictLearningSectionRejectsAKeyNeverReadOnFinish) {
  const auto root = doc("[pacing]\nperod_s = 0.004\n");
  const Section s(root, "pacing", "s.toml", true);
  EXPECT_DOUBLE_EQ(s.number("period_s", 0.004), 0.004);  // absent: the default
  EXPECT_EQ(error_of([&] { s.finish(); }), "s.toml: pacing.perod_s: unknown key; did you mean period_s?");
}

TEST(TomlSection, StrictLearningSectionAcceptsEveryKeyReadOrTested) {
  const auto root = doc("[pacing]\nperiod_s = 0.001\nmode = \"realtime\"\n");
  const Section s(root, "pacing", "s.toml", true);
  EXPECT_DOUBLE_EQ(s.number("period_s", 0.004), 0.001);
  EXPECT_TRUE(s.has("mode"));
  EXPECT_NO_THROW(s.finish());
}

TEST(TomlSection, SharedSectionIgnoresKeysOtherProgramsRead) {
  const auto root = doc("[pacing]\nmode = \"lockstep\"\n");
  const Section s(root, "pacing", "s.toml", false);
  EXPECT_NO_THROW(s.finish());
}

TEST(TomlSection, OneDeclaredKeyIsAKeyListNotAStrictFlag) {
  const auto root = doc("[c]\nk = 1\nj = 2\n");
  EXPECT_EQ(error_of([&] { Section(root, "c", "s.toml", {"k"}); }), "s.toml: c.j: unknown key; did you mean k?");
}

TEST(TomlSection, ReadingAKeyNotDeclaredIsAnInternalError) {
  const auto root = doc("");
  const Section s(root, "plant", "s.toml", {"step_s"});
  EXPECT_EQ(error_of([&] { s.number("h", 1.0); }), "internal: plant.h not declared");
}

TEST(TomlSection, SectionThatIsNotATableIsRejected) {
  const auto root = doc("plant = 3\n");
  EXPECT_EQ(error_of([&] { Section(root, "plant", "s.toml", {"step_s"}); }), "s.toml: [plant] must be a table");
  EXPECT_EQ(error_of([&] { Section(root, "plant", "s.toml", true); }), "s.toml: [plant] must be a table");
}

TEST(TomlSection, AbsentKeysAndSectionsReturnTheDefaults) {
  const auto root = doc("[c]\nother = 1\n");
  for (const char* name : {"c", "missing"}) {
    const Section s(root, name, "s.toml", false);
    EXPECT_FALSE(s.has("k"));
    EXPECT_DOUBLE_EQ(s.number("k", -2.5), -2.5);
    EXPECT_DOUBLE_EQ(s.positive("k", 3.0), 3.0);
    EXPECT_DOUBLE_EQ(s.non_negative("k", 0.0), 0.0);
    EXPECT_EQ(s.integer("k", 7, 1, 127), 7);
    EXPECT_TRUE(s.boolean("k", true));
    EXPECT_EQ(s.text("k", "lockstep", {"lockstep", "realtime"}), "lockstep");
    EXPECT_EQ(s.list("k", {1.0, 2.0}), (std::vector<double>{1.0, 2.0}));
    EXPECT_EQ((s.fixed<2>("k", {4.0, 5.0})), (std::array<double, 2>{4.0, 5.0}));
    EXPECT_EQ((s.vector<3>("k", Eigen::Vector3d(1.0, 2.0, 3.0))), Eigen::Vector3d(1.0, 2.0, 3.0));
  }
}

TEST(TomlSection, NumberAcceptsIntegersAndFloats) {
  const auto root = doc("[c]\ni = 3\nf = -0.25\n");
  const Section s(root, "c", "s.toml", true);
  EXPECT_DOUBLE_EQ(s.number("i", 0.0), 3.0);
  EXPECT_DOUBLE_EQ(s.number("f", 0.0), -0.25);
}

TEST(TomlSection, WrongTypesNameTheKeyAndTheTypeFound) {
  const auto root = doc("[c]\ns = \"x\"\nb = true\ni = 2\nf = 1.5\na = [1]\nt = {x = 1}\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ(error_of([&] { s.number("s", 0.0); }), "s.toml: c.s: expected a number, got a string");
  EXPECT_EQ(error_of([&] { s.number("b", 0.0); }), "s.toml: c.b: expected a number, got a boolean");
  EXPECT_EQ(error_of([&] { s.integer("f", 0, 0, 9); }), "s.toml: c.f: expected an integer, got a float");
  EXPECT_EQ(error_of([&] { s.boolean("i", false); }), "s.toml: c.i: expected true or false, got an integer");
  EXPECT_EQ(error_of([&] { s.text("a", "", {}); }), "s.toml: c.a: expected a string, got an array");
  EXPECT_EQ(error_of([&] { s.list("t", {}); }), "s.toml: c.t: expected an array of numbers, got a table");
}

TEST(TomlSection, NonFiniteNumbersAreRejected) {
  const auto root = doc("[c]\np = inf\nm = -inf\nn = nan\nl = [1.0, nan]\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ(error_of([&] { s.number("p", 0.0); }), "s.toml: c.p: must be finite (got inf)");
  EXPECT_EQ(error_of([&] { s.number("m", 0.0); }), "s.toml: c.m: must be finite (got -inf)");
  EXPECT_NE(error_of([&] { s.positive("n", 1.0); }).find("s.toml: c.n: must be finite"), std::string::npos);
  EXPECT_EQ(error_of([&] { s.list("l", {}); }), "s.toml: c.l: element 1 must be finite");
}

TEST(TomlSection, PositiveAndNonNegativeBounds) {
  const auto root = doc("[c]\nzero = 0\nneg = -1.5\nsmall = 1e-9\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ(error_of([&] { s.positive("zero", 1.0); }), "s.toml: c.zero: must be > 0 (got 0)");
  EXPECT_DOUBLE_EQ(s.positive("small", 1.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.non_negative("zero", 1.0), 0.0);
  EXPECT_EQ(error_of([&] { s.non_negative("neg", 1.0); }), "s.toml: c.neg: must be >= 0 (got -1.5)");
}

TEST(TomlSection, IntegerRangeIsInclusive) {
  const auto root = doc("[c]\nlo = 1\nhi = 127\nbelow = 0\nabove = 128\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ(s.integer("lo", 5, 1, 127), 1);
  EXPECT_EQ(s.integer("hi", 5, 1, 127), 127);
  EXPECT_EQ(error_of([&] { s.integer("below", 5, 1, 127); }), "s.toml: c.below: must be in [1, 127] (got 0)");
  EXPECT_EQ(error_of([&] { s.integer("above", 5, 1, 127); }), "s.toml: c.above: must be in [1, 127] (got 128)");
}

TEST(TomlSection, TextIsCheckedAgainstTheAllowedValues) {
  const auto root = doc("[c]\nmode = \"fast\"\nname = \"anything\"\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ(error_of([&] { s.text("mode", "lockstep", {"lockstep", "realtime"}); }),
            "s.toml: c.mode: \"fast\" is not one of \"lockstep\", \"realtime\"");
  EXPECT_EQ(s.text("mode", "lockstep", {"realtime", "fast"}), "fast");
  EXPECT_EQ(s.text("name", "", {}), "anything");  // no list: any string
}

TEST(TomlSection, BooleanReadsTheValue) {
  const auto root = doc("[c]\non = false\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_FALSE(s.boolean("on", true));
}

TEST(TomlSection, ListReadsNumbersAndChecksElementsAndLength) {
  const auto root = doc("[c]\nv = [1, 2.5, -3]\nbad = [1, \"2\"]\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ(s.list("v", {}), (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_EQ(s.list("v", {}, 3), (std::vector<double>{1.0, 2.5, -3.0}));
  EXPECT_EQ(error_of([&] { s.list("v", {}, 2); }), "s.toml: c.v: expected 2 numbers, got 3");
  EXPECT_EQ(error_of([&] { s.list("bad", {}); }), "s.toml: c.bad: element 1: expected a number, got a string");
}

TEST(TomlSection, FixedAndVectorNeedExactlyNNumbers) {
  const auto root = doc("[c]\ntwo = [0.1, 0.2]\nthree = [1, 2, 3]\n");
  const Section s(root, "c", "s.toml", false);
  EXPECT_EQ((s.fixed<2>("two", {0.0, 0.0})), (std::array<double, 2>{0.1, 0.2}));
  EXPECT_EQ(error_of([&] { s.fixed<2>("three", {0.0, 0.0}); }), "s.toml: c.three: expected 2 numbers, got 3");
  EXPECT_EQ(error_of([&] { s.fixed<3>("two", {0.0, 0.0, 0.0}); }), "s.toml: c.two: expected 3 numbers, got 2");
  EXPECT_EQ((s.vector<3>("three", Eigen::Vector3d::Zero())), Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(error_of([&] { s.vector<2>("three", Eigen::Vector2d::Zero()); }),
            "s.toml: c.three: expected 2 numbers, got 3");
}

TEST(TomlSection, FailNamesSourceSectionAndKey) {
  const auto root = doc("");
  const Section s(root, "robot", "cell.toml", false);
  EXPECT_EQ(error_of([&] { s.fail("elbow", "give either q0_rad or start_tool_m"); }),
            "cell.toml: robot.elbow: give either q0_rad or start_tool_m");
}

}  // namespace
}  // namespace hil::config
