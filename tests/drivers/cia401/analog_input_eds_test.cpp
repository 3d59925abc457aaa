// The committed EDS equals the text generated from the module's OD, parses,
// and describes every object of it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "drivers/canopen/eds.hpp"
#include "drivers/cia401/analog_input_od.hpp"

namespace hil::cia401 {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const std::string kPath = std::string(HIL_SOURCE_DIR) + "/drivers/cia401/analog_input.eds";

TEST(AnalogInputEds, CommittedFileEqualsTheTextGeneratedFromTheObjectDictionary) {
  const std::string committed = read_file(kPath);
  ASSERT_FALSE(committed.empty()) << kPath << " missing; regenerate with "
                                  << "build/bin/cia401_print_eds > " << kPath;
  EXPECT_EQ(committed, generate_analog_input_eds())
      << "analog_input.eds is stale; regenerate with build/bin/cia401_print_eds > " << kPath;
}

TEST(AnalogInputEds, ParsesAndAgreesWithTheObjectDictionaryEntryByEntry) {
  const std::string committed = read_file(kPath);
  const canopen::ObjectDictionary od = make_analog_input_object_dictionary();
  for (const auto& d : canopen::compare_eds(od, committed)) ADD_FAILURE() << d;
  const canopen::IniFile ini = canopen::parse_ini(committed);
  ASSERT_TRUE(ini.count("1000"));
  EXPECT_EQ(ini.at("1000").at("DefaultValue"), "0x00040191");
  ASSERT_TRUE(ini.count("6401SUB3"));
  EXPECT_EQ(ini.at("6401SUB3").at("DataType"), "0x0003");  // INTEGER16
  EXPECT_EQ(ini.at("6401SUB3").at("PDOMapping"), "1");
  EXPECT_FALSE(ini.count("6401SUB4"));
  // TPDO1 on 0x183, type 1, mapping the three channels.
  EXPECT_EQ(ini.at("1800SUB1").at("DefaultValue"), "0x00000183");
  EXPECT_EQ(ini.at("1800SUB2").at("DefaultValue"), "0x01");
  EXPECT_EQ(ini.at("1A00SUB0").at("DefaultValue"), "0x03");
  EXPECT_EQ(ini.at("1A00SUB1").at("DefaultValue"), "0x64010110");
  EXPECT_EQ(ini.at("1A00SUB3").at("DefaultValue"), "0x64010310");
  EXPECT_EQ(ini.at("6424SUB1").at("DefaultValue"), "32752");
  EXPECT_EQ(ini.at("6425SUB2").at("DefaultValue"), "-32768");
}

TEST(AnalogInputEds, AMissingChannelIsDetectedAsADifference) {
  const canopen::ObjectDictionary od = make_analog_input_object_dictionary();
  std::string text = generate_analog_input_eds();
  const auto pos = text.find("[6401sub2]");
  const auto pos_upper = text.find("[6401SUB2]");
  const auto at = pos != std::string::npos ? pos : pos_upper;
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 10, "[6409sub2]");
  EXPECT_FALSE(canopen::compare_eds(od, text).empty());
}

TEST(AnalogInputParameters, RefuseABadNodeIdAndCrossedLimits) {
  EXPECT_THROW(make_analog_input_object_dictionary({.node_id = 0}), canopen::CanopenError);
  EXPECT_THROW(make_analog_input_object_dictionary({.node_id = 128}), canopen::CanopenError);
  AnalogInputParameters p;
  p.upper_limit = -100;
  p.lower_limit = 100;
  EXPECT_THROW(p.validate(), canopen::CanopenError);
}

}  // namespace
}  // namespace hil::cia401
