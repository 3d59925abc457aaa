#include "drivers/config/toml_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace hil::config {
namespace {

struct TestError : std::runtime_error {
  explicit TestError(const std::string& m) : std::runtime_error(m) {}
};

std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("hil_config_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

TEST(TomlFile, ParseReturnsTheDocument) {
  const toml::table t = parse_toml<TestError>("[plant]\nstep_s = 1e-4\n", "s.toml");
  EXPECT_DOUBLE_EQ(t["plant"]["step_s"].value_or(0.0), 1e-4);
}

TEST(TomlFile, SyntaxErrorNamesSourceLineAndColumn) {
  // Line 2 is broken: "y = = 2" (a value is missing after the first '=').
  try {
    parse_toml<TestError>("x = 1\ny = = 2\n", "s.toml");
    FAIL() << "no error";
  } catch (const TestError& e) {
    const std::string m = e.what();
    EXPECT_TRUE(std::regex_search(m, std::regex(R"(^s\.toml:2:[1-9][0-9]*: \S)"))) << m;
  }
}

TEST(TomlFile, LoadReadsAndParsesAFile) {
  const auto path = write_file("ok.toml", "[scenario]\nname = \"demo\"\n");
  const toml::table t = load_toml<TestError>(path);
  EXPECT_EQ(t["scenario"]["name"].value_or(std::string{}), "demo");
  std::filesystem::remove(path);
}

TEST(TomlFile, LoadSyntaxErrorNamesThePath) {
  const auto path = write_file("bad.toml", "[scenario]\nname = \"demo\"\n[scenario\n");
  try {
    load_toml<TestError>(path);
    FAIL() << "no error";
  } catch (const TestError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path + ":3:", 0), 0u) << m;
  }
  std::filesystem::remove(path);
}

TEST(TomlFile, MissingFileIsTheCallersError) {
  EXPECT_THROW(
      {
        try {
          load_toml<TestError>("/nonexistent/scenario.toml");
        } catch (const TestError& e) {
          EXPECT_STREQ(e.what(), "cannot read the configuration file /nonexistent/scenario.toml");
          throw;
        }
      },
      TestError);
}

}  // namespace
}  // namespace hil::config
