// The emulated board, driven frame by frame over the loopback bus.
#include "drivers/ati/ft_sensor_device.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ati_bench.hpp"
#include "drivers/ati/ati_error.hpp"
#include "drivers/ati/status_word.hpp"

using namespace hil::ati;
using namespace hil::ati::test;
using hil::can::CanFrame;
using namespace std::chrono_literals;

namespace {

struct Board {
  explicit Board(FtSensorDeviceConfig cfg = {})
      : net(hil::can::LoopbackNetwork::create("board")),
        dev_bus(net->endpoint()),
        host(net->endpoint()),
        device(*dev_bus, GaugeModel::mini45_like(), cfg) {}

  /// Send `f` from the host and let the board handle everything queued;
  /// returns the board's replies.
  std::vector<CanFrame> ask(const CanFrame& f) {
    host->send(f);
    while (device.poll(0us)) {
    }
    std::vector<CanFrame> out;
    while (auto rx = host->receive_frame(0us)) out.push_back(rx->frame);
    return out;
  }
  std::vector<CanFrame> sync() { return ask(CanFrame::classic(kSyncCobId, {})); }

  Gauges read_sg() {
    const auto r = ask(encode_request(0x01, Opcode::kReadSg));
    EXPECT_EQ(r.size(), 2u);
    return merge_gauges(*decode_sg_first(r.at(0)), *decode_sg_second(r.at(1)));
  }
  std::uint16_t read_status() {
    const auto r = ask(encode_request(0x01, Opcode::kReadSg));
    return decode_sg_first(r.at(0))->status;
  }

  std::shared_ptr<hil::can::LoopbackNetwork> net;
  std::unique_ptr<hil::can::LoopbackBus> dev_bus, host;
  FtSensorDevice device;
};

}  // namespace

TEST(AtiFtSensorDevice, ReadSgAnswersTwoFramesInOrderWithModelGauges) {
  Board b;
  const Wrench wr = make_wrench(100, -50, 200, 1, 2, -3);
  b.device.set_sample(wr);
  b.sync();
  const auto r = b.ask(encode_request(0x01, Opcode::kReadSg));
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, 0x010u);
  EXPECT_EQ(r[0].length, 8);
  EXPECT_EQ(r[1].id, 0x011u);
  EXPECT_EQ(r[1].length, 6);
  const Gauges g = merge_gauges(*decode_sg_first(r[0]), *decode_sg_second(r[1]));
  const Vector6d ideal = b.device.model().ideal_gauges(wr);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(g[i], std::lround(ideal(i))) << "sg" << i;
  EXPECT_EQ(decode_sg_first(r[0])->status, 0);
}

TEST(AtiFtSensorDevice, AnswersWithTheSampleTakenAtTheLatestSync) {
  Board b;
  b.device.set_sample(make_wrench(100, 0, 0, 0, 0, 0));
  b.sync();
  const Gauges at_sync = b.device.sampled_gauges();
  b.device.set_sample(make_wrench(-400, 0, 0, 0, 0, 0));  // after SYNC k: not yet measured
  EXPECT_EQ(b.read_sg(), at_sync);
  b.sync();
  EXPECT_NE(b.read_sg(), at_sync);
}

TEST(AtiFtSensorDevice, InfoRequestsAnswerModelAndConfig) {
  FtSensorDeviceConfig cfg;
  cfg.serial = "AB123456";
  cfg.firmware = {3, 8, 7};
  Board b(cfg);
  EXPECT_EQ(decode_serial(b.ask(encode_request(0x01, Opcode::kSerial)).at(0)), "AB123456");
  EXPECT_EQ(decode_firmware(b.ask(encode_request(0x01, Opcode::kFirmware)).at(0)),
            (FirmwareVersion{3, 8, 7}));
  EXPECT_EQ(decode_counts(b.ask(encode_request(0x01, Opcode::kCountsPerUnit)).at(0)),
            (CountsPerUnit{1'000'000, 1'000'000}));
  EXPECT_EQ(decode_unit_codes(b.ask(encode_request(0x01, Opcode::kUnitCodes)).at(0)), (UnitCodes{2, 3}));
  EXPECT_TRUE(decode_diag_adc(b.ask(encode_request(0x01, Opcode::kDiagAdc, 2)).at(0)));
  const auto row = b.ask(encode_request(0x01, Opcode::kMatrixRow, 4));
  ASSERT_EQ(row.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const auto p = decode_matrix_row_part(row[k]);
    ASSERT_TRUE(p);
    EXPECT_EQ(p->part, k);
    EXPECT_EQ(p->coefficients[0], b.device.model().calibration()(4, 2 * k));
    EXPECT_EQ(p->coefficients[1], b.device.model().calibration()(4, 2 * k + 1));
  }
  const auto base = b.ask(encode_request(0x01, Opcode::kSetBase, 0x05));
  ASSERT_EQ(base.size(), 1u);
  EXPECT_EQ(base[0].id, 0x01Du);
  EXPECT_EQ(base[0].length, 0);
  EXPECT_EQ(b.device.pending_base(), 0x05);
  EXPECT_EQ(b.ask(encode_request(0x01, Opcode::kSetBaud, 1)).size(), 1u);
  EXPECT_EQ(b.device.pending_baud_code(), 1);
  EXPECT_EQ(b.device.base(), 0x01);  // still answering on the old base
}

TEST(AtiFtSensorDevice, InvalidCalibrationSlotEchoesAndSetsBadCalibration) {
  Board b;
  const auto echo = b.ask(encode_request(0x01, Opcode::kSetActiveCal, 3));
  ASSERT_EQ(echo.size(), 1u);
  EXPECT_EQ(decode_set_active_cal_reply(echo[0]), 3);
  EXPECT_EQ(b.read_status(), status_bit::kBadCalibration | status_bit::kAnyError);
  b.ask(encode_request(0x01, Opcode::kSetActiveCal, 0));
  EXPECT_EQ(b.read_status(), 0);
}

TEST(AtiFtSensorDevice, ResetReturnsToSlotZeroWithoutReply) {
  Board b;
  b.ask(encode_request(0x01, Opcode::kSetActiveCal, 7));
  EXPECT_EQ(b.device.active_calibration(), 7);
  EXPECT_TRUE(b.ask(encode_request(0x01, Opcode::kReset)).empty());
  EXPECT_EQ(b.device.active_calibration(), 0);
  EXPECT_EQ(b.read_status(), 0);
}

TEST(AtiFtSensorDevice, WrongLengthIsIgnoredAndCounted) {
  Board b;
  EXPECT_TRUE(b.ask(CanFrame::classic(0x010, {0x00})).empty());        // READ_SG with 1 byte
  EXPECT_TRUE(b.ask(CanFrame::classic(0x012, {})).empty());            // MATRIX_ROW without row
  EXPECT_TRUE(b.ask(CanFrame::classic(0x012, {9})).empty());           // row 9
  EXPECT_TRUE(b.ask(CanFrame::classic(0x016, {16})).empty());          // slot 16
  EXPECT_EQ(b.device.counters().malformed, 4u);
  EXPECT_EQ(b.device.counters().requests, 0u);
  EXPECT_EQ(b.read_sg().size(), 6u);  // still alive
}

TEST(AtiFtSensorDevice, UnknownOpcodeIsIgnoredAndCounted) {
  Board b;
  for (std::uint32_t id : {0x011u, 0x013u, 0x014u, 0x01Au, 0x01Bu}) EXPECT_TRUE(b.ask(CanFrame::classic(id, {})).empty());
  EXPECT_EQ(b.device.counters().unknown_opcode, 5u);
  EXPECT_TRUE(b.ask(CanFrame::classic(0x020, {})).empty());  // other base: silently ignored
  EXPECT_TRUE(b.ask(CanFrame::classic(0x010, {}, true)).empty());  // extended ID 0x010
  EXPECT_EQ(b.device.counters().unknown_opcode + b.device.counters().malformed, 5u);
}

TEST(AtiFtSensorDevice, OldFirmwareHasNoCountsOrUnitCodes) {
  FtSensorDeviceConfig cfg;
  cfg.firmware = {3, 6, 0};
  Board b(cfg);
  EXPECT_TRUE(b.ask(encode_request(0x01, Opcode::kCountsPerUnit)).empty());
  EXPECT_TRUE(b.ask(encode_request(0x01, Opcode::kUnitCodes)).empty());
}

TEST(AtiFtSensorDevice, StreamingSendsBothRepliesAtEachSync) {
  FtSensorDeviceConfig cfg;
  cfg.streaming = true;
  Board b(cfg);
  b.device.set_sample(make_wrench(0, 0, 100, 0, 0, 0));
  const auto r = b.sync();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].id, 0x010u);
  EXPECT_EQ(r[1].id, 0x011u);
  EXPECT_EQ(merge_gauges(*decode_sg_first(r[0]), *decode_sg_second(r[1])), b.device.sampled_gauges());
  EXPECT_EQ(b.sync().size(), 2u);
}

TEST(AtiFtSensorDevice, OverloadRailsGaugesAndSetsAnyError) {
  Board b;
  b.device.set_sample(make_wrench(5000, 0, 0, 0, 0, 0));  // ~8x full scale
  b.sync();
  const Gauges g = b.read_sg();
  int railed = 0;
  for (auto v : g) railed += (v == 32767 || v == -32767);
  EXPECT_GE(railed, 1);
  EXPECT_EQ(b.read_status(), status_bit::kAnyError);
  EXPECT_EQ(b.device.counters().saturated_samples, 1u);
}

TEST(AtiFtSensorDevice, NoiseIsSeededAndHasTheConfiguredSigma) {
  FtSensorDeviceConfig cfg;
  cfg.noise_counts = 4.0;
  cfg.seed = 42;
  Board a(cfg), b(cfg);
  cfg.seed = 43;
  Board c(cfg);
  double sum = 0, sum2 = 0;
  int n = 0;
  bool differs = false;
  const Vector6d ideal = a.device.model().ideal_gauges(Wrench{});
  for (int k = 0; k < 500; ++k) {
    a.sync();
    b.sync();
    c.sync();
    ASSERT_EQ(a.device.sampled_gauges(), b.device.sampled_gauges());
    differs = differs || a.device.sampled_gauges() != c.device.sampled_gauges();
    for (int i = 0; i < 6; ++i) {
      const double e = a.device.sampled_gauges()[i] - ideal(i);
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_TRUE(differs);
  // 3000 draws: the standard error of the sigma estimate is about
  // 4/sqrt(6000) = 0.05; rounding adds 1/12 count^2 of variance.
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.5);
  EXPECT_NEAR(sigma, std::sqrt(16.0 + 1.0 / 12.0), 0.3);
}

TEST(AtiFtSensorDevice, BadConfigIsRefused) {
  auto net = hil::can::LoopbackNetwork::create();
  auto bus = net->endpoint();
  FtSensorDeviceConfig cfg;
  cfg.base = 0x80;
  EXPECT_THROW(FtSensorDevice(*bus, GaugeModel::mini45_like(), cfg), AtiConfigError);
  cfg = {};
  cfg.serial = "TOO-LONG-SERIAL";
  EXPECT_THROW(FtSensorDevice(*bus, GaugeModel::mini45_like(), cfg), AtiConfigError);
  cfg = {};
  cfg.noise_counts = -1;
  EXPECT_THROW(FtSensorDevice(*bus, GaugeModel::mini45_like(), cfg), AtiConfigError);
}

TEST(AtiFtSensorDevice, FailedRepliesAreCountedWithTheBusStatusNotThrown) {
  Board b;
  b.sync();
  b.dev_bus->fail_sends(hil::can::SendErrc::kQueueFull);
  EXPECT_TRUE(b.ask(encode_request(0x01, Opcode::kReadSg)).empty());
  EXPECT_EQ(b.device.counters().sends.failed, 2u);  // both READ_SG reply frames lost
  EXPECT_EQ(b.device.counters().sends.last_error, hil::can::SendErrc::kQueueFull);
  b.dev_bus->fail_sends({});
  EXPECT_EQ(b.ask(encode_request(0x01, Opcode::kReadSg)).size(), 2u);
  EXPECT_EQ(b.device.counters().sends.sent, 2u);
}

TEST(AtiFtSensorDevice, IgnoredRequestsAreCountedWithTheirReason) {
  Board b;
  CanFrame bad = encode_request(0x01, Opcode::kReadSg);
  bad.length = 3;  // READ_SG is a 1-byte request
  EXPECT_TRUE(b.ask(bad).empty());
  EXPECT_EQ(b.device.counters().malformed, 1u);
  EXPECT_EQ(b.device.counters().last_rejected_id, bad.id);
  EXPECT_STRNE(b.device.counters().last_reject_reason, "");
}
