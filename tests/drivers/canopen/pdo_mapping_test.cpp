#include "drivers/canopen/pdo_mapping.hpp"

#include <gtest/gtest.h>

namespace hil::canopen {
namespace {

TEST(PdoMapEntry, RawValueIsIndexSubBits) {
  const PdoMapEntry e{0x6071, 0x00, 16};
  EXPECT_EQ(e.raw(), 0x60710010u);
  EXPECT_EQ(PdoMapEntry::from_raw(0x60640020u), (PdoMapEntry{0x6064, 0, 32}));
  EXPECT_TRUE(PdoMapEntry::from_raw(0x00050008u).is_dummy());
}

TEST(PdoPayload, EncodesLittleEndianInMappingOrder) {
  PdoPayload p({{0x6040, 0, 16}, {0x6071, 0, 16}});
  p.set<std::uint16_t>(0x6040, 0, 0x000F);
  p.set<std::int16_t>(0x6071, 0, -250);  // 0xFF06
  ASSERT_EQ(p.size_bytes(), 4u);
  const auto b = p.bytes();
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.end()),
            (std::vector<std::uint8_t>{0x0F, 0x00, 0x06, 0xFF}));
  const can::CanFrame f = p.frame(0x203);
  EXPECT_EQ(f.id, 0x203u);
  EXPECT_EQ(f.length, 4);
}

TEST(PdoPayload, DecodesWhatItParses) {
  PdoPayload p({{0x6064, 0, 32}, {0x606C, 0, 32}});
  const std::uint8_t frame[8] = {0x78, 0x56, 0x34, 0x12, 0xFF, 0xFF, 0xFF, 0xFF};
  ASSERT_TRUE(p.assign(frame));
  EXPECT_EQ(p.get<std::int32_t>(0x6064, 0), 0x12345678);
  EXPECT_EQ(p.get<std::int32_t>(0x606C, 0), -1);
}

TEST(PdoPayload, ShortPayloadIsRefusedAndKeepsOldValues) {
  PdoPayload p({{0x6041, 0, 16}, {0x6077, 0, 16}});
  const std::uint8_t good[4] = {0x37, 0x02, 0x10, 0x00};
  ASSERT_TRUE(p.assign(good));
  const std::uint8_t shorter[3] = {1, 2, 3};
  EXPECT_FALSE(p.assign(shorter));
  EXPECT_EQ(p.get<std::uint16_t>(0x6041, 0), 0x0237);
  EXPECT_EQ(p.get<std::int16_t>(0x6077, 0), 16);
}

TEST(PdoPayload, BitFieldsPackLsbFirstAndSignExtend) {
  // 1-bit BOOLEAN, 7-bit dummy, then a 12-bit signed field: bits 8..19.
  PdoPayload p({{0x2003, 0, 1}, {0x0005, 0, 7}, {0x2100, 0, 12}});
  p.set<bool>(0x2003, 0, true);
  p.set<std::int16_t>(0x2100, 0, -3);  // 12-bit two's complement 0xFFD
  ASSERT_EQ(p.size_bytes(), 3u);
  const auto b = p.bytes();
  EXPECT_EQ(b[0], 0x01);
  EXPECT_EQ(b[1], 0xFD);
  EXPECT_EQ(b[2], 0x0F);
  EXPECT_TRUE(p.get<bool>(0x2003, 0));
  EXPECT_EQ(p.get<std::int16_t>(0x2100, 0), -3);
  EXPECT_EQ(p.get<std::uint16_t>(0x2100, 0), 0x0FFD);
}

TEST(PdoPayload, MappingOver64BitsOrUnknownObjectThrows) {
  EXPECT_THROW(PdoPayload({{0x6064, 0, 32}, {0x606C, 0, 32}, {0x6041, 0, 8}}), CanopenError);
  PdoPayload p({{0x6041, 0, 16}});
  EXPECT_THROW(p.set<std::uint16_t>(0x6040, 0, 1), CanopenError);
}

}  // namespace
}  // namespace hil::canopen
