// The committed EDS file equals the text generated from the drive's OD,
// and describes every object of it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "drivers/canopen/eds.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"

namespace hil::cia402 {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(DriveEds, CommittedFileEqualsTheTextGeneratedFromTheObjectDictionary) {
  const std::string path = std::string(HIL_SOURCE_DIR) + "/drivers/cia402/drive.eds";
  const std::string committed = read_file(path);
  ASSERT_FALSE(committed.empty()) << path << " missing; regenerate with "
                                  << "build/bin/drive-emu --print-eds > drivers/cia402/drive.eds";
  EXPECT_EQ(committed, generate_drive_eds())
      << "drive.eds is stale; regenerate with build/bin/drive-emu --print-eds > " << path;
}

TEST(DriveEds, CommittedFileAgreesWithTheObjectDictionaryEntryByEntry) {
  const std::string committed =
      read_file(std::string(HIL_SOURCE_DIR) + "/drivers/cia402/drive.eds");
  const canopen::ObjectDictionary od = make_drive_object_dictionary();
  const auto differences = canopen::compare_eds(od, committed);
  for (const auto& d : differences) ADD_FAILURE() << d;
  const canopen::IniFile ini = canopen::parse_ini(committed);
  ASSERT_TRUE(ini.count("6502"));
  EXPECT_EQ(ini.at("1000").at("DefaultValue").find("0x00020192") != std::string::npos ||
                ini.at("1000").at("DefaultValue") == "131474",
            true)
      << ini.at("1000").at("DefaultValue");
  // The default CST mapping is written in the EDS.
  EXPECT_TRUE(ini.count("1600SUB1"));
  EXPECT_TRUE(ini.count("1A01SUB2"));
}

TEST(DriveEds, MissingModeOrMappingIsDetectedAsADifference) {
  const canopen::ObjectDictionary od = make_drive_object_dictionary();
  std::string text = generate_drive_eds();
  const auto pos = text.find("[6502]");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 6, "[6503]");
  EXPECT_FALSE(canopen::compare_eds(od, text).empty());
}

// The drive's own defaults on CAN FD (what a master that keeps them sees).
TEST(DriveObjectDictionary, OnCanFdALoadEncoderDriveDefaultsToTheSixteenByteTpdo1) {
  DriveParameters p;
  p.load_encoder_increments = 4096;
  p.can_fd = true;
  const auto od = make_drive_object_dictionary(p);
  EXPECT_EQ(od.get<std::uint8_t>(0x1A00, 0), 4);
  EXPECT_EQ(od.get<std::uint32_t>(0x1A00, 1), 0x60640020u);
  EXPECT_EQ(od.get<std::uint32_t>(0x1A00, 2), 0x606C0020u);
  EXPECT_EQ(od.get<std::uint32_t>(0x1A00, 3), 0x60E40120u);
  EXPECT_EQ(od.get<std::uint32_t>(0x1A00, 4), 0x60E50120u);
  EXPECT_NE(od.get<std::uint32_t>(0x1802, 1) & 0x80000000u, 0u);  // TPDO3 invalid
  p.can_fd = false;  // classic: TPDO1 8 bytes, TPDO3 the load encoder
  const auto classic = make_drive_object_dictionary(p);
  EXPECT_EQ(classic.get<std::uint8_t>(0x1A00, 0), 2);
  EXPECT_EQ(classic.get<std::uint32_t>(0x1802, 1), 0x381u);
}

}  // namespace
}  // namespace hil::cia402
