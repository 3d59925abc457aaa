#include "drivers/canopen/object_dictionary.hpp"

#include <gtest/gtest.h>

#include "drivers/canopen/communication_objects.hpp"
#include "test_device.hpp"

namespace hil::canopen {
namespace {

TEST(ObjectDictionary, TypedGetReturnsDefaultsOfEachType) {
  ObjectDictionary od = test::make_test_od();
  EXPECT_EQ(od.get<std::uint32_t>(0x1000, 0), 0x00020192u);
  EXPECT_EQ(od.get<std::int16_t>(0x6071, 0), 0);
  EXPECT_EQ(od.get<std::uint16_t>(0x6072, 0), 1000);
  EXPECT_FLOAT_EQ(od.get<float>(0x2002, 0), 1.5f);
  EXPECT_FALSE(od.get<bool>(0x2003, 0));
  EXPECT_EQ(od.get<std::string>(0x1008, 0), "hil test drive with a long name");
  EXPECT_EQ(od.get<std::uint32_t>(0x1018, 1), 0x12345678u);
  EXPECT_EQ(od.get<std::uint8_t>(0x1018, 0), 4);  // highest sub-index
}

TEST(ObjectDictionary, ValuesAreStoredLittleEndian) {
  ObjectDictionary od = test::make_test_od();
  ASSERT_EQ(od.set<std::int16_t>(0x6071, 0, -2), SdoAbortCode::kOk);
  const auto b = od.bytes(0x6071, 0);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], 0xFE);
  EXPECT_EQ(b[1], 0xFF);
  const auto id = od.bytes(0x1000, 0);
  EXPECT_EQ(std::vector<std::uint8_t>(id.begin(), id.end()),
            (std::vector<std::uint8_t>{0x92, 0x01, 0x02, 0x00}));
}

TEST(ObjectDictionary, TypedAccessWithTheWrongTypeThrowsNamingTheObject) {
  ObjectDictionary od = test::make_test_od();
  try {
    (void)od.get<std::uint32_t>(0x6071, 0);
    FAIL() << "no throw";
  } catch (const OdError& e) {
    EXPECT_NE(std::string(e.what()).find("0x6071:00"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("INTEGER16"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)od.get<std::uint16_t>(0x6099, 0), OdError);
}

TEST(ObjectDictionary, CheckedWriteReportsTheSpecAbortCodes) {
  ObjectDictionary od = test::make_test_od();
  const std::uint8_t two[2] = {1, 0};
  const std::uint8_t four[4] = {1, 0, 0, 0};
  EXPECT_EQ(od.write(0x6099, 0, two, WriteOrigin::kSdo), SdoAbortCode::kObjectDoesNotExist);
  EXPECT_EQ(od.write(0x6071, 1, two, WriteOrigin::kSdo), SdoAbortCode::kSubindexDoesNotExist);
  EXPECT_EQ(od.write(0x6041, 0, two, WriteOrigin::kSdo), SdoAbortCode::kReadOnly);
  EXPECT_EQ(od.write(0x1000, 0, four, WriteOrigin::kSdo), SdoAbortCode::kReadOnly);  // const
  EXPECT_EQ(od.write(0x6071, 0, four, WriteOrigin::kSdo), SdoAbortCode::kLengthMismatch);
  EXPECT_EQ(od.write(0x6072, 0, two, WriteOrigin::kRpdo), SdoAbortCode::kNotMappable);
  EXPECT_EQ(od.set<std::int16_t>(0x6071, 0, 1001, WriteOrigin::kSdo), SdoAbortCode::kValueRange);
  EXPECT_EQ(od.set<std::int16_t>(0x6071, 0, -1001, WriteOrigin::kSdo), SdoAbortCode::kValueRange);
  EXPECT_EQ(od.set<std::int16_t>(0x6071, 0, 1000, WriteOrigin::kSdo), SdoAbortCode::kOk);
  EXPECT_EQ(od.get<std::int16_t>(0x6071, 0), 1000);
  const std::uint8_t bool2 = 2;
  EXPECT_EQ(od.write(0x2003, 0, {&bool2, 1}, WriteOrigin::kSdo), SdoAbortCode::kValueRange);
  // Local writes skip access rights but not the length check.
  EXPECT_EQ(od.set<std::uint16_t>(0x6041, 0, 0x0237), SdoAbortCode::kOk);
  EXPECT_EQ(od.write(0x6041, 0, four, WriteOrigin::kLocal), SdoAbortCode::kLengthMismatch);
  EXPECT_EQ(od.check_read(0x2000, 0), SdoAbortCode::kWriteOnly);
  EXPECT_EQ(od.check_read(0x2000, 0, WriteOrigin::kLocal), SdoAbortCode::kOk);
}

TEST(ObjectDictionary, WriteHookCanRefuseAndWrittenCallbackSeesTheStoredValue) {
  ObjectDictionary od = test::make_test_od();
  int written = 0;
  std::uint16_t seen = 0;
  od.add_write_hook(0x6040, [](const OdWrite& w) {
    return get_le<std::uint16_t>(w.data.data()) == 0xDEAD ? SdoAbortCode::kDataTransfer
                                                          : SdoAbortCode::kOk;
  });
  od.add_written_callback(0x6040, [&](std::uint16_t i, std::uint8_t s, WriteOrigin o) {
    ++written;
    seen = od.get<std::uint16_t>(i, s);
    EXPECT_EQ(o, WriteOrigin::kSdo);
  });
  EXPECT_EQ(od.set<std::uint16_t>(0x6040, 0, 0xDEAD, WriteOrigin::kSdo), SdoAbortCode::kDataTransfer);
  EXPECT_EQ(od.get<std::uint16_t>(0x6040, 0), 0);  // refused value not stored
  EXPECT_EQ(written, 0);
  EXPECT_EQ(od.set<std::uint16_t>(0x6040, 0, 0x000F, WriteOrigin::kSdo), SdoAbortCode::kOk);
  EXPECT_EQ(written, 1);
  EXPECT_EQ(seen, 0x000F);
}

TEST(ObjectDictionary, BadDefinitionsAreRefusedWithTheValueInTheMessage) {
  ObjectDictionary od;
  od.add(OdObject::variable(0x2000, "A", DataType::kUnsigned8, Access::kRw, std::int64_t{1}));
  EXPECT_THROW(od.add(OdObject::variable(0x2000, "again", DataType::kUnsigned8, Access::kRw)), OdError);
  try {
    od.add(OdObject::variable(0x2001, "B", DataType::kUnsigned8, Access::kRw, std::int64_t{300}));
    FAIL();
  } catch (const OdError& e) {
    EXPECT_NE(std::string(e.what()).find("300"), std::string::npos) << e.what();
  }
  EXPECT_THROW(od.add(OdObject::variable(0x2002, "C", DataType::kInteger16, Access::kRw,
                                         std::int64_t{5}, false, std::int64_t{10}, std::int64_t{20})),
               OdError);
  EXPECT_THROW(od.add(OdObject::variable(0x2003, "D", DataType::kUnsigned16, Access::kRw,
                                         std::string("x"))),
               OdError);
  EXPECT_FALSE(od.contains(0x2001));
}

TEST(ObjectDictionary, ResetToDefaultsRestoresOnlyTheGivenRange) {
  ObjectDictionary od = test::make_test_od();
  od.set<std::uint16_t>(0x1017, 0, 100);
  od.set<std::int16_t>(0x6071, 0, 5);
  od.reset_to_defaults(0x1000, 0x1FFF);
  EXPECT_EQ(od.get<std::uint16_t>(0x1017, 0), 0);
  EXPECT_EQ(od.get<std::int16_t>(0x6071, 0), 5);
  od.reset_to_defaults();
  EXPECT_EQ(od.get<std::int16_t>(0x6071, 0), 0);
}

TEST(CommunicationObjects, PdoRecordsCarryTheConfiguredDefaults) {
  ObjectDictionary od = test::make_test_od();
  EXPECT_EQ(od.get<std::uint32_t>(0x1400, 1), 0x200u + test::kNode);
  EXPECT_EQ(od.get<std::uint32_t>(0x1800, 1), 0x180u + test::kNode);
  EXPECT_EQ(od.get<std::uint32_t>(0x1801, 1), 0x280u + test::kNode);
  EXPECT_EQ(od.get<std::uint32_t>(0x1802, 1), 0x80000000u | (0x380u + test::kNode));  // unused: invalid
  EXPECT_EQ(od.get<std::uint8_t>(0x1801, 2), 0xFF);
  EXPECT_EQ(od.get<std::uint16_t>(0x1801, 3), 20);
  EXPECT_EQ(od.get<std::uint8_t>(0x1A00, 0), 2);
  EXPECT_EQ(od.get<std::uint32_t>(0x1A00, 1), 0x60640020u);
  EXPECT_EQ(od.get<std::uint32_t>(0x1600, 2), 0x60710010u);
  EXPECT_EQ(od.get<std::uint8_t>(0x1003, 0), 0);
  EXPECT_EQ(od.get<std::uint8_t>(0x1016, 0), 4);
}

TEST(CommunicationObjects, InvalidParametersAreRefused) {
  ObjectDictionary od;
  CommunicationParameters p;
  p.node_id = 0;
  EXPECT_THROW(add_communication_objects(od, p), CanopenError);
  p.node_id = 1;
  p.tpdos = {{5, true, 0, 1, 0, 0, {}}};
  EXPECT_THROW(add_communication_objects(od, p), CanopenError);
  p.tpdos = {{1, true, 0, 1, 0, 0, {{0x6064, 0, 32}, {0x606C, 0, 32}, {0x6041, 0, 16}}}};
  ObjectDictionary od2;
  EXPECT_THROW(add_communication_objects(od2, p), CanopenError);
}

}  // namespace
}  // namespace hil::canopen
