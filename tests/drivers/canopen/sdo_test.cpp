// SDO server (raw frames, one thread) and SDO client (against a node run in
// a second thread) on the loopback bus.
#include <gtest/gtest.h>

#include "test_device.hpp"

namespace hil::canopen {
namespace {

using test::abort_code_of;
using test::NodeFixture;
using test::sdo_request;

struct SdoServerTest : ::testing::Test {
  NodeFixture f;
  void SetUp() override {
    f.node.start(0);
    f.master_frames();  // drop the boot-up message
  }
  /// Sends a request and returns the single response.
  can::CanFrame exchange(std::initializer_list<std::uint8_t> bytes) {
    f.send(sdo_request(bytes));
    auto frames = f.master_frames();
    EXPECT_EQ(frames.size(), 1u);
    if (frames.empty()) return {};
    EXPECT_EQ(frames[0].id, 0x580u + test::kNode);
    EXPECT_EQ(frames[0].length, 8);
    return frames[0];
  }
  void expect_abort(std::initializer_list<std::uint8_t> request, SdoAbortCode code) {
    const can::CanFrame r = exchange(request);
    EXPECT_EQ(r.data[0], 0x80);
    EXPECT_EQ(abort_code_of(r), static_cast<std::uint32_t>(code))
        << std::hex << abort_code_of(r) << " expected " << static_cast<std::uint32_t>(code);
  }
};

TEST_F(SdoServerTest, ExpeditedUploadOfDeviceType) {
  const can::CanFrame r = exchange({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0});
  EXPECT_EQ(r.data[0], 0x43);  // expedited, size indicated, 4 bytes
  EXPECT_EQ(r.data[1], 0x00);
  EXPECT_EQ(r.data[2], 0x10);
  EXPECT_EQ(get_le<std::uint32_t>(r.data.data() + 4), 0x00020192u);
}

TEST_F(SdoServerTest, ExpeditedDownloadStoresTheValue) {
  const can::CanFrame r = exchange({0x2B, 0x71, 0x60, 0x00, 0x2C, 0x01, 0, 0});  // 300
  EXPECT_EQ(r.data[0], 0x60);
  EXPECT_EQ(f.node.od().get<std::int16_t>(0x6071, 0), 300);
}

TEST_F(SdoServerTest, AbortCodesForBadRequests) {
  expect_abort({0x40, 0x99, 0x60, 0x00, 0, 0, 0, 0}, SdoAbortCode::kObjectDoesNotExist);
  expect_abort({0x40, 0x18, 0x10, 0x09, 0, 0, 0, 0}, SdoAbortCode::kSubindexDoesNotExist);
  expect_abort({0x2B, 0x41, 0x60, 0x00, 1, 0, 0, 0}, SdoAbortCode::kReadOnly);
  expect_abort({0x23, 0x00, 0x10, 0x00, 1, 0, 0, 0}, SdoAbortCode::kReadOnly);  // const 0x1000
  expect_abort({0x40, 0x00, 0x20, 0x00, 0, 0, 0, 0}, SdoAbortCode::kWriteOnly);
  expect_abort({0x2B, 0x71, 0x60, 0x00, 0xE9, 0x03, 0, 0}, SdoAbortCode::kValueRange);  // 1001
  expect_abort({0x23, 0x71, 0x60, 0x00, 1, 0, 0, 0}, SdoAbortCode::kLengthMismatch);  // 4 bytes to INT16
  expect_abort({0x2F, 0x71, 0x60, 0x00, 1, 0, 0, 0}, SdoAbortCode::kLengthMismatch);  // 1 byte
  expect_abort({0xE0, 0x00, 0x10, 0x00, 0, 0, 0, 0}, SdoAbortCode::kCommandSpecifier);  // ccs 7
  expect_abort({0xA0, 0x00, 0x10, 0x00, 0, 0, 0, 0}, SdoAbortCode::kCommandSpecifier);  // block upload
  expect_abort({0x60, 0, 0, 0, 0, 0, 0, 0}, SdoAbortCode::kCommandSpecifier);  // segment without transfer
  EXPECT_EQ(f.node.od().get<std::int16_t>(0x6071, 0), 0);  // nothing was stored
}

// CiA 301 Table 22 (SDO abort codes): 0602 0000h "object does not exist in
// the object dictionary", 0609 0011h "sub-index does not exist". Both the
// expedited (0x23/0x2B) and the segmented (0x21) download initiates.
TEST_F(SdoServerTest, DownloadToAMissingObjectAbortsWith06020000) {
  for (std::uint8_t command : {std::uint8_t{0x2B}, std::uint8_t{0x23}, std::uint8_t{0x21}}) {
    SCOPED_TRACE("command specifier 0x" + std::to_string(command));
    const can::CanFrame r = exchange({command, 0x99, 0x60, 0x00, 0x05, 0x00, 0x00, 0x00});  // 0x6099:00
    EXPECT_EQ(r.data[0], 0x80) << "abort";
    EXPECT_EQ(r.data[1], 0x99);
    EXPECT_EQ(r.data[2], 0x60);
    EXPECT_EQ(r.data[3], 0x00);
    EXPECT_EQ(abort_code_of(r), 0x06020000u) << std::hex << abort_code_of(r);
  }
}

TEST_F(SdoServerTest, DownloadToAMissingSubIndexAbortsWith06090011) {
  // 0x1018 identity has sub-indices 0..4; 0x6071 target torque only 0.
  struct Target {
    std::uint8_t index_lo, index_hi, sub;
  };
  for (const Target t : {Target{0x18, 0x10, 0x09}, Target{0x71, 0x60, 0x01}}) {
    for (std::uint8_t command : {std::uint8_t{0x2B}, std::uint8_t{0x23}, std::uint8_t{0x21}}) {
      SCOPED_TRACE("command 0x" + std::to_string(command) + " sub " + std::to_string(t.sub));
      const can::CanFrame r = exchange({command, t.index_lo, t.index_hi, t.sub, 0x05, 0x00, 0x00, 0x00});
      EXPECT_EQ(r.data[0], 0x80) << "abort";
      EXPECT_EQ(r.data[1], t.index_lo);
      EXPECT_EQ(r.data[2], t.index_hi);
      EXPECT_EQ(r.data[3], t.sub);
      EXPECT_EQ(abort_code_of(r), 0x06090011u) << std::hex << abort_code_of(r);
    }
  }
  EXPECT_EQ(f.node.od().get<std::int16_t>(0x6071, 0), 0) << "sub-index 0 untouched";
}

TEST_F(SdoServerTest, RequestWithWrongDlcIsIgnored) {
  f.send(can::CanFrame::classic(cob::sdo_rx(test::kNode), {0x40, 0x00, 0x10, 0x00}));
  EXPECT_TRUE(f.master_frames().empty());
  EXPECT_EQ(f.node.sdo().bad_frames(), 1u);
  // Still answers a proper request afterwards.
  EXPECT_EQ(exchange({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}).data[0], 0x43);
}

TEST_F(SdoServerTest, RequestsForOtherNodesAreNotAnswered) {
  f.send(sdo_request({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}, test::kNode + 1));
  EXPECT_TRUE(f.master_frames().empty());
}

TEST_F(SdoServerTest, SegmentedUploadOfDeviceNameWithToggleBit) {
  const std::string name = "hil test drive with a long name";
  can::CanFrame r = exchange({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0});
  ASSERT_EQ(r.data[0], 0x41);  // segmented, size indicated
  ASSERT_EQ(get_le<std::uint32_t>(r.data.data() + 4), name.size());
  std::string got;
  std::uint8_t toggle = 0;
  for (int i = 0; i < 10; ++i) {
    r = exchange({static_cast<std::uint8_t>(0x60 | (toggle << 4)), 0, 0, 0, 0, 0, 0, 0});
    ASSERT_EQ(r.data[0] >> 5, 0);
    ASSERT_EQ((r.data[0] >> 4) & 1, toggle);
    const std::size_t len = 7 - ((r.data[0] >> 1) & 7);
    got.append(r.data.begin() + 1, r.data.begin() + 1 + len);
    if (r.data[0] & 1) break;
    toggle ^= 1;
  }
  EXPECT_EQ(got, name);
  EXPECT_FALSE(f.node.sdo().transfer_in_progress());
}

TEST_F(SdoServerTest, SegmentedUploadWithRepeatedToggleIsAborted) {
  ASSERT_EQ(exchange({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}).data[0], 0x41);
  ASSERT_EQ(exchange({0x60, 0, 0, 0, 0, 0, 0, 0}).data[0] >> 5, 0);
  expect_abort({0x60, 0, 0, 0, 0, 0, 0, 0}, SdoAbortCode::kToggleBit);  // toggle not alternated
  EXPECT_FALSE(f.node.sdo().transfer_in_progress());
}

TEST_F(SdoServerTest, SegmentedDownloadChecksToggleAndIndicatedSize) {
  // "abcdefghij" (10 bytes) to 0x2001 in two segments.
  ASSERT_EQ(exchange({0x21, 0x01, 0x20, 0x00, 10, 0, 0, 0}).data[0], 0x60);
  ASSERT_EQ(exchange({0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}).data[0], 0x20);
  expect_abort({0x00, 'h', 'i', 'j', 0, 0, 0, 0}, SdoAbortCode::kToggleBit);  // toggle must be 1
  EXPECT_EQ(f.node.od().get<std::string>(0x2001, 0), "lbl");

  ASSERT_EQ(exchange({0x21, 0x01, 0x20, 0x00, 10, 0, 0, 0}).data[0], 0x60);
  ASSERT_EQ(exchange({0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}).data[0], 0x20);
  // Last segment with 2 bytes (n = 5): 9 bytes in total, 10 indicated.
  expect_abort({0x10 | (5 << 1) | 1, 'h', 'i', 0, 0, 0, 0, 0}, SdoAbortCode::kLengthMismatch);
  EXPECT_EQ(f.node.od().get<std::string>(0x2001, 0), "lbl");

  ASSERT_EQ(exchange({0x21, 0x01, 0x20, 0x00, 10, 0, 0, 0}).data[0], 0x60);
  ASSERT_EQ(exchange({0x00, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}).data[0], 0x20);
  EXPECT_EQ(exchange({0x10 | (4 << 1) | 1, 'h', 'i', 'j', 0, 0, 0, 0}).data[0], 0x30);
  EXPECT_EQ(f.node.od().get<std::string>(0x2001, 0), "abcdefghij");
  // A segmented download of 3 bytes to a 2-byte object is refused at once.
  expect_abort({0x21, 0x71, 0x60, 0x00, 3, 0, 0, 0}, SdoAbortCode::kLengthMismatch);
}

// CiA 301 leaves the segmented length to the object; this server buffers at
// most 255 bytes: 36 segments of 7 bytes (252) and one of 4 (256 > 255)
// are refused with 0x06070012 on that segment.
TEST_F(SdoServerTest, SegmentedDownloadOf256BytesIsAbortedAsTooLong) {
  ASSERT_EQ(exchange({0x20, 0x01, 0x20, 0x00, 0, 0, 0, 0}).data[0], 0x60);  // size not indicated
  for (std::uint8_t i = 0; i < 36; ++i) {
    const std::uint8_t t = static_cast<std::uint8_t>((i & 1) << 4);
    ASSERT_EQ(exchange({t, 'a', 'b', 'c', 'd', 'e', 'f', 'g'}).data[0], 0x20 | t) << "segment " << int(i);
  }
  // Segment 37 (toggle 0), 4 bytes (n = 3), not the last: 256 bytes buffered.
  expect_abort({static_cast<std::uint8_t>(3 << 1), 'h', 'i', 'j', 'k', 0, 0, 0}, SdoAbortCode::kLengthTooHigh);
  EXPECT_EQ(f.node.od().get<std::string>(0x2001, 0), "lbl");
}

TEST_F(SdoServerTest, StalledSegmentedTransferTimesOut) {
  ASSERT_EQ(exchange({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}).data[0], 0x41);
  f.node.sdo().set_segment_timeout_ms(100);
  f.node.process(50'000);
  EXPECT_TRUE(f.master_frames().empty());
  f.node.process(150'000);
  auto frames = f.master_frames();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(abort_code_of(frames[0]), static_cast<std::uint32_t>(SdoAbortCode::kTimeout));
}

TEST_F(SdoServerTest, ClientAbortEndsTheTransferSilently) {
  ASSERT_EQ(exchange({0x40, 0x08, 0x10, 0x00, 0, 0, 0, 0}).data[0], 0x41);
  f.send(sdo_request({0x80, 0x08, 0x10, 0x00, 0, 0, 0x04, 0x05}));
  EXPECT_TRUE(f.master_frames().empty());
  EXPECT_FALSE(f.node.sdo().transfer_in_progress());
}

TEST_F(SdoServerTest, NoSdoServiceInStopped) {
  f.send(make_nmt_frame(NmtCommand::kStop, test::kNode));
  f.master_frames();
  f.send(sdo_request({0x40, 0x00, 0x10, 0x00, 0, 0, 0, 0}));
  EXPECT_TRUE(f.master_frames().empty());
}

// --- client against a live node --------------------------------------------

struct SdoClientTest : ::testing::Test {
  NodeFixture f;
  std::unique_ptr<test::DeviceThread> device;
  void SetUp() override {
    f.node.start(0);
    f.master_frames();
    device = std::make_unique<test::DeviceThread>(f);
  }
  void TearDown() override { device->stop(); }
  SdoClient client(std::chrono::milliseconds timeout = std::chrono::milliseconds(2000)) {
    return SdoClient(*f.master_bus, test::kNode, timeout);
  }
};

TEST_F(SdoClientTest, TypedReadAndWrite) {
  SdoClient sdo = client();
  EXPECT_EQ(sdo.read<std::uint32_t>(0x1000, 0), 0x00020192u);
  sdo.write<std::int16_t>(0x6071, 0, -123);
  EXPECT_EQ(sdo.read<std::int16_t>(0x6071, 0), -123);
  sdo.write<float>(0x2002, 0, 2.25f);
  EXPECT_FLOAT_EQ(sdo.read<float>(0x2002, 0), 2.25f);
}

TEST_F(SdoClientTest, SegmentedStringReadAndWrite) {
  SdoClient sdo = client();
  EXPECT_EQ(sdo.read_string(0x1008, 0), "hil test drive with a long name");
  sdo.write_string(0x2001, 0, "a label longer than seven bytes");
  EXPECT_EQ(sdo.read_string(0x2001, 0), "a label longer than seven bytes");
  sdo.write_string(0x2001, 0, "");
  EXPECT_EQ(sdo.read_string(0x2001, 0), "");
}

// A string of up to 4 bytes goes expedited with its size indicated (0x23 | n << 2);
// the server checks the indicated size against the object's type.
TEST_F(SdoClientTest, ShortStringIsWrittenExpeditedWithItsSize) {
  SdoClient sdo = client();
  sdo.write_string(0x2001, 0, "ab");
  EXPECT_EQ(sdo.read_string(0x2001, 0), "ab");
  // 2 bytes to the 4-byte REAL32 0x2002: the indicated size makes the server
  // refuse it with 0x06070010 (without it the server would take 4 bytes).
  try {
    sdo.write_string(0x2002, 0, "ab");
    FAIL() << "no throw";
  } catch (const SdoAbort& e) {
    EXPECT_EQ(e.code(), SdoAbortCode::kLengthMismatch);
  }
}

TEST_F(SdoClientTest, ServerAbortBecomesSdoAbortWithNodeIndexAndCode) {
  SdoClient sdo = client();
  try {
    sdo.write<std::int16_t>(0x6071, 0, 2000);
    FAIL() << "no throw";
  } catch (const SdoAbort& e) {
    EXPECT_EQ(e.node(), test::kNode);
    EXPECT_EQ(e.index(), 0x6071);
    EXPECT_EQ(e.subindex(), 0);
    EXPECT_EQ(e.code(), SdoAbortCode::kValueRange);
    const std::string what = e.what();
    EXPECT_NE(what.find("0x6071:00"), std::string::npos) << what;
    EXPECT_NE(what.find("0x06090030"), std::string::npos) << what;
  }
  try {
    (void)sdo.read<std::uint16_t>(0x1234, 0);
    FAIL() << "no throw";
  } catch (const SdoAbort& e) {
    EXPECT_EQ(e.code(), SdoAbortCode::kObjectDoesNotExist);
  }
}

TEST_F(SdoClientTest, TypedReadWithWrongSizeIsALengthMismatch) {
  SdoClient sdo = client();
  try {
    (void)sdo.read<std::uint32_t>(0x6071, 0);  // 2-byte object
    FAIL() << "no throw";
  } catch (const SdoAbort& e) {
    EXPECT_EQ(e.code(), SdoAbortCode::kLengthMismatch);
  }
}

TEST_F(SdoClientTest, SilentServerTimesOutWith05040000) {
  device->mute = true;
  SdoClient sdo = client(std::chrono::milliseconds(50));
  try {
    (void)sdo.read<std::uint32_t>(0x1000, 0);
    FAIL() << "no throw";
  } catch (const SdoAbort& e) {
    EXPECT_EQ(e.code(), SdoAbortCode::kTimeout);
    EXPECT_NE(std::string(e.what()).find("0x05040000"), std::string::npos) << e.what();
  }
}

TEST_F(SdoClientTest, OtherFramesWhileWaitingGoToTheSink) {
  std::vector<std::uint32_t> seen;
  // A heartbeat of another node already on the wire before the request.
  auto other = f.net->endpoint();
  const std::uint8_t state = 0x05;
  other->send(can::CanFrame::classic(cob::heartbeat(9), {&state, 1}));
  SdoClient sdo(*f.master_bus, test::kNode, std::chrono::milliseconds(2000),
                [&](const can::ReceivedFrame& rf) { seen.push_back(rf.frame.id); });
  EXPECT_EQ(sdo.read<std::uint32_t>(0x1000, 0), 0x00020192u);
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0], 0x709u);
}

TEST(SdoClient, RejectsBadNodeAndTimeout) {
  auto net = can::LoopbackNetwork::create();
  auto bus = net->endpoint();
  EXPECT_THROW(SdoClient(*bus, 0), CanopenError);
  EXPECT_THROW(SdoClient(*bus, 128), CanopenError);
  EXPECT_THROW(SdoClient(*bus, 1, std::chrono::milliseconds(0)), CanopenError);
}

TEST(SdoAbortCode, NumbersAreTheSpecs) {
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kObjectDoesNotExist), 0x06020000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kSubindexDoesNotExist), 0x06090011u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kReadOnly), 0x06010002u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kWriteOnly), 0x06010001u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kValueRange), 0x06090030u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kLengthMismatch), 0x06070010u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kTimeout), 0x05040000u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kCommandSpecifier), 0x05040001u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kNotMappable), 0x06040041u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kPdoLengthExceeded), 0x06040042u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kDeviceState), 0x08000022u);
  EXPECT_EQ(static_cast<std::uint32_t>(SdoAbortCode::kToggleBit), 0x05030000u);
  EXPECT_STREQ(to_string(SdoAbortCode::kSubindexDoesNotExist), "sub-index does not exist");
}

}  // namespace
}  // namespace hil::canopen
