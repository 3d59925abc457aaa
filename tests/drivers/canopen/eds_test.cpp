// The EDS generated from an OD, read back with an INI reader written here
// (independent of the library's parse_ini), agrees with the OD.
#include "drivers/canopen/eds.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "test_device.hpp"

namespace hil::canopen {
namespace {

using Sections = std::map<std::string, std::map<std::string, std::string>>;

Sections read_ini(const std::string& text) {
  Sections s;
  std::istringstream in(text);
  std::string line, section;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == ';') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find('=');
    s[section][line.substr(0, eq)] = line.substr(eq + 1);
  }
  return s;
}

long long num(const std::string& s) { return std::strtoll(s.c_str(), nullptr, 0); }

TEST(Eds, SectionsAndValuesMatchTheObjectDictionary) {
  const ObjectDictionary od = test::make_test_od();
  const Sections eds = read_ini(generate_eds(od, {}));

  EXPECT_EQ(num(eds.at("DeviceInfo").at("VendorNumber")), 0x12345678);
  EXPECT_EQ(num(eds.at("DeviceInfo").at("ProductNumber")), 0x402);
  EXPECT_EQ(eds.at("DeviceInfo").at("ProductName"), "hil test drive with a long name");
  EXPECT_EQ(eds.at("DeviceInfo").at("NrOfRXPDO"), "4");
  EXPECT_EQ(eds.at("FileInfo").at("EDSVersion"), "4.0");
  EXPECT_EQ(eds.at("MandatoryObjects").at("SupportedObjects"), "3");

  // Every object listed exactly once across the three lists.
  std::size_t listed = 0;
  for (const char* list : {"MandatoryObjects", "OptionalObjects", "ManufacturerObjects"}) {
    const auto& sec = eds.at(list);
    const long long n = num(sec.at("SupportedObjects"));
    for (long long i = 1; i <= n; ++i) {
      const auto index = static_cast<std::uint16_t>(num(sec.at(std::to_string(i))));
      EXPECT_TRUE(od.contains(index)) << list << " lists " << index;
      if (std::string(list) == "ManufacturerObjects") {
        EXPECT_TRUE(index >= 0x2000 && index < 0x6000);
      }
      ++listed;
    }
  }
  EXPECT_EQ(listed, od.objects().size());

  // Spot checks, values written here from the test OD definition.
  const auto& dev_type = eds.at("1000");
  EXPECT_EQ(dev_type.at("ParameterName"), "Device type");
  EXPECT_EQ(num(dev_type.at("ObjectType")), 0x7);
  EXPECT_EQ(num(dev_type.at("DataType")), 0x0007);
  EXPECT_EQ(dev_type.at("AccessType"), "const");
  EXPECT_EQ(num(dev_type.at("DefaultValue")), 0x00020192);
  EXPECT_EQ(dev_type.at("PDOMapping"), "0");

  const auto& torque = eds.at("6071");
  EXPECT_EQ(num(torque.at("DataType")), 0x0003);
  EXPECT_EQ(torque.at("AccessType"), "rww");
  EXPECT_EQ(torque.at("PDOMapping"), "1");
  EXPECT_EQ(num(torque.at("LowLimit")), -1000);
  EXPECT_EQ(num(torque.at("HighLimit")), 1000);

  EXPECT_EQ(num(eds.at("1018").at("ObjectType")), 0x9);
  EXPECT_EQ(num(eds.at("1018").at("SubNumber")), 5);
  EXPECT_EQ(num(eds.at("1018sub1").at("DefaultValue")), 0x12345678);
  EXPECT_EQ(num(eds.at("1003").at("ObjectType")), 0x8);
  EXPECT_EQ(num(eds.at("1A00sub1").at("DefaultValue")), 0x60640020);
  EXPECT_EQ(num(eds.at("1A01sub0").at("DefaultValue")), 2);
  EXPECT_EQ(num(eds.at("1801sub2").at("DefaultValue")), 0xFF);
  EXPECT_EQ(num(eds.at("1801sub3").at("DefaultValue")), 20);
  EXPECT_EQ(num(eds.at("1400sub1").at("DefaultValue")), 0x200 + test::kNode);
  EXPECT_EQ(eds.at("1008").at("DefaultValue"), "hil test drive with a long name");
  EXPECT_EQ(num(eds.at("1008").at("DataType")), 0x0009);
  EXPECT_EQ(num(eds.at("2002").at("DataType")), 0x0008);
  EXPECT_DOUBLE_EQ(std::strtod(eds.at("2002").at("DefaultValue").c_str(), nullptr), 1.5);

  // Every OD entry has its section with the right type and access.
  for (const auto& [index, obj] : od.objects()) {
    for (const OdEntry& e : obj.entries) {
      char name[16];
      if (obj.kind == ObjectKind::kVar) {
        std::snprintf(name, sizeof name, "%04X", unsigned{index});
      } else {
        std::snprintf(name, sizeof name, "%04Xsub%X", unsigned{index}, unsigned{e.subindex});
      }
      ASSERT_TRUE(eds.count(name)) << name;
      EXPECT_EQ(num(eds.at(name).at("DataType")), static_cast<long long>(e.type)) << name;
      EXPECT_EQ(eds.at(name).at("AccessType"), to_string(e.access)) << name;
      EXPECT_EQ(eds.at(name).at("ParameterName"), e.name) << name;
    }
  }
}

TEST(Eds, CompareFindsNoDifferenceForTheGeneratedFileAndNamesEachEdit) {
  const ObjectDictionary od = test::make_test_od();
  const std::string text = generate_eds(od);
  EXPECT_TRUE(compare_eds(od, text).empty());

  std::string edited = text;
  const std::string from = "[6071]\nParameterName=Target torque\nObjectType=0x7\nDataType=0x0003\nAccessType=rww";
  const auto pos = edited.find(from);
  ASSERT_NE(pos, std::string::npos);
  edited.replace(pos, from.size(),
                 "[6071]\nParameterName=Target torque\nObjectType=0x7\nDataType=0x0003\nAccessType=ro");
  edited += "\n[2FFF]\nParameterName=Extra\nObjectType=0x7\nDataType=0x0005\nAccessType=ro\n";
  const auto diffs = compare_eds(od, edited);
  ASSERT_EQ(diffs.size(), 2u);
  EXPECT_NE(diffs[0].find("6071"), std::string::npos) << diffs[0];
  EXPECT_NE(diffs[0].find("AccessType"), std::string::npos) << diffs[0];
  EXPECT_NE(diffs[1].find("2FFF"), std::string::npos) << diffs[1];
}

TEST(Eds, ParseIniNamesTheBadLine) {
  try {
    parse_ini("[A]\nx=1\nthis is not ini\n");
    FAIL();
  } catch (const CanopenError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

TEST(Eds, MissingMandatoryObjectIsRefused) {
  ObjectDictionary od;
  od.add(OdObject::variable(0x1000, "Device type", DataType::kUnsigned32, Access::kConst));
  EXPECT_THROW(generate_eds(od), OdError);
}

}  // namespace
}  // namespace hil::canopen
