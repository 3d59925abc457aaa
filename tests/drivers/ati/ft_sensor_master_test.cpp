// The master against the emulated board (and against a hand-driven fake
// board for the ordering faults), over the loopback bus.
#include "drivers/ati/ft_sensor_master.hpp"

#include <gtest/gtest.h>

#include "ati_bench.hpp"
#include "drivers/ati/ati_error.hpp"
#include "drivers/ati/status_word.hpp"

using namespace hil::ati;
using namespace hil::ati::test;
using hil::can::CanFrame;
using namespace std::chrono_literals;

namespace {

/// Quantisation bound of row r: every gauge is off by at most half a count
/// after rounding, so |Δw_r| <= 0.5 · Σ_j |K(r, j)|.
Vector6d quantisation_bound(const Matrix6d& k) {
  Vector6d b;
  for (int r = 0; r < 6; ++r) b(r) = 0.5 * k.row(r).cwiseAbs().sum() + 1e-9;
  return b;
}

void expect_within(const Wrench& got, const Wrench& want, const Vector6d& tol) {
  const Vector6d d = (got.as_vector() - want.as_vector()).cwiseAbs();
  for (int r = 0; r < 6; ++r) EXPECT_LE(d(r), tol(r)) << "axis " << r << " got " << got.as_vector()(r)
                                                      << " want " << want.as_vector()(r);
}

FtSensorMasterConfig quick() {
  FtSensorMasterConfig c;
  c.reply_timeout = 200ms;
  c.attempts = 2;
  return c;
}

}  // namespace

TEST(AtiFtSensorMaster, StartReadsEverythingTheBoardHolds) {
  FtSensorDeviceConfig dc;
  dc.serial = "SN000042";
  Bench b(dc, quick());
  const auto& info = b.start();
  EXPECT_TRUE(b.master.started());
  EXPECT_EQ(info.serial, "SN000042");
  EXPECT_EQ(info.firmware, (FirmwareVersion{3, 8, 12}));
  EXPECT_EQ(info.counts, (CountsPerUnit{1'000'000, 1'000'000}));
  EXPECT_EQ(info.units, (UnitCodes{2, 3}));
  EXPECT_EQ(info.calibration, b.device.model().calibration());  // bit-exact float32
  EXPECT_EQ(info.startup_status, 0);
  // K computed independently: C / 1e6 (units N and N-m).
  for (int r = 0; r < 6; ++r)
    for (int j = 0; j < 6; ++j)
      EXPECT_DOUBLE_EQ(info.si_matrix(r, j), double(b.device.model().calibration()(r, j)) / 1e6);
}

TEST(AtiFtSensorMaster, StartWithoutBoardTimesOutNamingTheStep) {
  auto net = hil::can::LoopbackNetwork::create();
  auto bus = net->endpoint();
  auto cfg = quick();
  cfg.reply_timeout = 20ms;
  cfg.attempts = 1;
  FtSensorMaster m(*bus, cfg);
  try {
    m.start();
    FAIL() << "no throw";
  } catch (const AtiStartupError& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("FIRMWARE"), std::string::npos) << s;
    EXPECT_NE(s.find("nothing received"), std::string::npos) << s;
  }
  EXPECT_FALSE(m.started());
  EXPECT_FALSE(m.request());  // cyclic call before start: refused, no throw
  EXPECT_THROW(m.info(), AtiError);
}

TEST(AtiFtSensorMaster, BadCalibrationSlotIsRefusedAtStart) {
  auto mc = quick();
  mc.calibration_index = 2;
  Bench b({}, mc);
  try {
    b.start();
    FAIL() << "no throw";
  } catch (const AtiStartupError& e) {
    const std::string s = e.what();
    EXPECT_NE(s.find("calibration slot 2 is not valid"), std::string::npos) << s;
    EXPECT_NE(s.find("bit 6 bad active calibration"), std::string::npos) << s;
  }
}

TEST(AtiFtSensorMaster, CriticalStatusAtStartIsRefused) {
  Bench b({}, quick());
  b.device.inject_status(status_bit::kSupplyTooLow);
  EXPECT_THROW(b.start(), AtiStartupError);
}

TEST(AtiFtSensorMaster, WrenchRoundTripsWithinQuantisation) {
  Bench b({}, quick());
  const auto& info = b.start();
  b.master.set_bias(b.device.model().offset_counts());  // the known zero
  const Vector6d tol = quantisation_bound(info.si_matrix);
  EXPECT_LT(tol.head<3>().maxCoeff(), 0.1);   // N: the resolution is realistic
  EXPECT_LT(tol.tail<3>().maxCoeff(), 0.01);  // N·m
  for (const Wrench& w : {make_wrench(0, 0, 0, 0, 0, 0), make_wrench(10, -20, 30, 0.5, -1.5, 2.5),
                          make_wrench(-650, 600, -640, 55, -58, 59), make_wrench(0.03, 0, 0, 0, 0, 0.001)}) {
    b.device.set_sample(w);
    const auto s = b.cycle();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->status, SampleStatus::kOk) << s->describe();
    expect_within(s->wrench, w, tol);
  }
}

TEST(AtiFtSensorMaster, WrenchIsCalibrationTimesGaugesMinusBias) {
  // Independent recomputation of w = C·(sg − bias)/counts with plain loops.
  Bench b({}, quick());
  b.start();
  Vector6d bias;
  bias << 10, -20, 30, -40, 50, -60;
  b.master.set_bias(bias);
  b.device.set_sample(make_wrench(100, 200, -300, 4, -5, 6));
  const auto s = b.cycle();
  ASSERT_TRUE(s);
  const auto& c = b.device.model().calibration();
  for (int r = 0; r < 6; ++r) {
    double acc = 0;
    for (int j = 0; j < 6; ++j) acc += double(c(r, j)) * (s->gauges[j] - bias(j));
    EXPECT_NEAR(s->wrench.as_vector()(r), acc / 1e6, 1e-9);
  }
}

TEST(AtiFtSensorMaster, TareRemovesTheGaugeOffsets) {
  Bench b({}, quick());
  const auto& info = b.start();
  const Vector6d tol = quantisation_bound(info.si_matrix);
  b.device.set_sample(Wrench{});
  auto s = b.cycle();
  ASSERT_TRUE(s);
  // Untared, the offsets (a few hundred counts) show as a wrench.
  EXPECT_GT((s->wrench.as_vector().cwiseAbs() - tol).maxCoeff(), 1.0);
  EXPECT_TRUE(b.master.tare());
  const Wrench w = make_wrench(25, -5, 120, 0.2, 0.3, -0.4);
  b.device.set_sample(w);
  s = b.cycle();
  ASSERT_TRUE(s);
  // Bias = offset rounded; both the tare and the sample are rounded once.
  expect_within(s->wrench, w, 2.0 * tol);
}

TEST(AtiFtSensorMaster, TareAverageUsesTheMeanOfNSamples) {
  FtSensorDeviceConfig dc;
  dc.noise_counts = 3.0;
  Bench b(dc, quick());
  b.start();
  b.device.set_sample(Wrench{});
  b.master.tare_average(64);
  Vector6d expected_bias = Vector6d::Zero();
  for (int k = 0; k < 64; ++k) {
    ASSERT_TRUE(b.master.tare_pending());
    auto s = b.cycle();
    ASSERT_TRUE(s);
    for (int i = 0; i < 6; ++i) expected_bias(i) += s->gauges[i] / 64.0;
  }
  EXPECT_FALSE(b.master.tare_pending());
  EXPECT_LT((b.master.bias() - expected_bias).cwiseAbs().maxCoeff(), 1e-9);
  // The mean of 64 noisy samples is within 4 standard errors (3/8 count) of the offsets.
  EXPECT_LT((b.master.bias() - b.device.model().offset_counts()).cwiseAbs().maxCoeff(), 4 * 3.0 / 8.0 + 0.5);
}

TEST(AtiFtSensorMaster, CriticalStatusBitsBecomeASensorFaultWithTheirNames) {
  Bench b({}, quick());
  b.start();
  b.device.inject_status(status_bit::kTemperatureTooHigh);
  auto s = b.cycle();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kSensorFault);
  EXPECT_FALSE(s->usable());
  EXPECT_EQ(s->status_word, status_bit::kTemperatureTooHigh | status_bit::kAnyError);
  EXPECT_EQ(s->describe(), "sensor fault: bit 11 sensor temperature too high (critical), bit 15 any error");

  b.device.inject_status(status_bit::kWatchdogReset);
  s = b.cycle();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kWarning);
  EXPECT_TRUE(s->usable());
  EXPECT_NE(s->describe().find("bit 0 watchdog reset"), std::string::npos);
}

TEST(AtiFtSensorMaster, MissingReplyIsReportedAndLateRepliesIgnored) {
  Bench b({}, quick());
  b.start();
  b.sync();
  b.master.request();
  // Nothing delivered to the board: the caller's deadline passes.
  EXPECT_TRUE(b.master.waiting());
  EXPECT_TRUE(b.master.missing());
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kMissing);
  EXPECT_FALSE(b.master.missing());  // nothing outstanding any more
  b.pump();                          // the late replies arrive now
  EXPECT_FALSE(b.master.poll_result());
  EXPECT_EQ(b.master.counters().unexpected, 2u);
  EXPECT_EQ(b.master.counters().missing, 1u);
  // The next cycle works again.
  s = b.cycle();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kOk);
}

TEST(AtiFtSensorMaster, RequestWhileStillWaitingReportsTheOldSampleMissing) {
  Bench b({}, quick());
  b.start();
  b.master.request();
  b.master.request();
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kMissing);
  EXPECT_EQ(s->sequence, 1u);
}

TEST(AtiFtSensorMaster, StaleSecondReplyBeforeTheFirstIsDroppedAndTheSampleStillCompletes) {
  Bench b({}, quick());
  b.start();
  b.master.request();
  const auto stale = encode_sg_reply(0x01, 0, Gauges{9, 9, 9, 9, 9, 9});
  const auto frames = encode_sg_reply(0x01, 0, Gauges{1, 2, 3, 4, 5, 6});
  EXPECT_TRUE(b.master.handle(stale[1]));  // tail of a reply that came after its deadline
  EXPECT_FALSE(b.master.poll_result());
  EXPECT_TRUE(b.master.waiting());
  b.master.handle(frames[0]);
  b.master.handle(frames[1]);
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kOk);
  EXPECT_EQ(s->gauges, (Gauges{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(b.master.counters().out_of_order, 1u);
}

TEST(AtiFtSensorMaster, NewFirstReplySupersedesAnUnfinishedOne) {
  Bench b({}, quick());
  b.start();
  b.master.request();
  const auto stale = encode_sg_reply(0x01, 0, Gauges{9, 9, 9, 9, 9, 9});
  const auto frames = encode_sg_reply(0x01, 0, Gauges{1, 2, 3, 4, 5, 6});
  b.master.handle(stale[0]);  // its second half was lost
  b.master.handle(frames[0]);
  EXPECT_FALSE(b.master.poll_result());
  EXPECT_TRUE(b.master.waiting());
  b.master.handle(frames[1]);
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kOk);
  EXPECT_EQ(s->gauges, (Gauges{1, 2, 3, 4, 5, 6}));  // no half of the stale reply in it
  EXPECT_EQ(b.master.counters().out_of_order, 1u);
}

TEST(AtiFtSensorMaster, ALateReplyStraddlingTheNextRequestDoesNotCorruptIt) {
  // Cycle k: the reply misses its deadline; its second half arrives only
  // after request k+1 went out. Sample k+1 must be k+1's gauges.
  Bench b({}, quick());
  b.start();
  b.master.request();
  EXPECT_TRUE(b.master.missing());
  const auto late = encode_sg_reply(0x01, 0, Gauges{9, 9, 9, 9, 9, 9});
  b.master.handle(late[0]);  // after the deadline: nobody waits
  b.master.request();
  b.master.handle(late[1]);
  const auto frames = encode_sg_reply(0x01, 0, Gauges{1, 2, 3, 4, 5, 6});
  b.master.handle(frames[0]);
  b.master.handle(frames[1]);
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kMissing);
  s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kOk);
  EXPECT_EQ(s->gauges, (Gauges{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(s->sequence, 2u);
  EXPECT_FALSE(b.master.poll_result());
}

TEST(AtiFtSensorMaster, WrongLengthReplyIsIgnoredAndCounted) {
  Bench b({}, quick());
  b.start();
  b.master.request();
  auto frames = encode_sg_reply(0x01, 0, Gauges{1, 2, 3, 4, 5, 6});
  auto bad = frames[0];
  bad.length = 7;
  EXPECT_TRUE(b.master.handle(bad));
  EXPECT_EQ(b.master.counters().malformed, 1u);
  EXPECT_TRUE(b.master.waiting());
  b.master.handle(frames[0]);
  b.master.handle(frames[1]);
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->gauges, (Gauges{1, 2, 3, 4, 5, 6}));
  EXPECT_FALSE(b.master.handle(CanFrame::classic(0x181, {1, 2})));  // not the sensor's
}

TEST(AtiFtSensorMaster, SaturatedGaugesAreFlaggedAndNamed) {
  Bench b({}, quick());
  b.start();
  b.device.set_sample(make_wrench(5000, 0, 0, 0, 0, 0));
  auto s = b.cycle();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kSaturated);
  EXPECT_FALSE(s->usable());
  EXPECT_NE(s->describe().find("railed gauges"), std::string::npos) << s->describe();
}

TEST(AtiFtSensorMaster, StreamingModeSendsNoRequestsAndTakesUnaskedReplies) {
  FtSensorDeviceConfig dc;
  dc.streaming = true;
  auto mc = quick();
  mc.streaming = true;
  Bench b(dc, mc);
  const auto& info = b.start();
  b.master.set_bias(b.device.model().offset_counts());
  const std::size_t before = b.net->history().size();
  const Wrench w = make_wrench(-30, 40, 500, 1, -2, 3);
  b.device.set_sample(w);
  for (int k = 0; k < 3; ++k) {
    b.master.request();
    b.sync();
    b.pump();
    auto s = b.master.poll_result();
    ASSERT_TRUE(s);
    EXPECT_EQ(s->status, SampleStatus::kOk);
    expect_within(s->wrench, w, quantisation_bound(info.si_matrix));
  }
  // Only SYNCs and the board's two replies per cycle: no READ_SG request.
  const auto h = b.net->history();
  ASSERT_EQ(h.size() - before, 9u);
  for (std::size_t i = before; i < h.size(); ++i) EXPECT_TRUE(h[i].id == 0x080 || h[i].length > 0);
}

TEST(AtiFtSensorMaster, StreamingLostSecondFrameRecoversOnNextSample) {
  auto mc = quick();
  mc.streaming = true;
  Bench b({}, mc);
  b.start();
  b.master.request();
  const auto f = encode_sg_reply(0x01, 0, Gauges{1, 2, 3, 4, 5, 6});
  b.master.handle(f[0]);  // its second frame is lost
  b.master.handle(f[0]);  // next SYNC's sample
  b.master.handle(f[1]);
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kOutOfOrder);
  s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->status, SampleStatus::kOk);
}

// A streamed reply that arrived before request() (the bus handled before
// SYNC k was sent) answers an earlier SYNC: it is not sample k, which is
// the one after request(). Two such replies queued, then SYNC k's.
TEST(AtiFtSensorMaster, StreamingDropsResultsOfEarlierSyncsAtRequest) {
  auto mc = quick();
  mc.streaming = true;
  Bench b({}, mc);
  b.start();
  const auto old1 = encode_sg_reply(0x01, 0, Gauges{1, 1, 1, 1, 1, 1});
  const auto old2 = encode_sg_reply(0x01, 0, Gauges{2, 2, 2, 2, 2, 2});
  for (const auto* f : {&old1, &old2}) {
    b.master.handle((*f)[0]);
    b.master.handle((*f)[1]);
  }
  b.master.request();  // SYNC k sent
  EXPECT_FALSE(b.master.poll_result()) << "a reply of an earlier SYNC was taken for SYNC k's";
  EXPECT_EQ(b.master.counters().stale_results, 2u);
  const auto fresh = encode_sg_reply(0x01, 0, Gauges{7, 7, 7, 7, 7, 7});
  b.master.handle(fresh[0]);
  b.master.handle(fresh[1]);
  auto s = b.master.poll_result();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->gauges, (Gauges{7, 7, 7, 7, 7, 7}));
}

TEST(AtiFtSensorMaster, UnitsOtherThanSiAreConverted) {
  // A board calibrated in lbf / lbf-in: counts per unit 1e6, so C =
  // 1e6 · (lbf per count); the master must still report N and N·m.
  const auto si = GaugeModel::mini45_like();
  Matrix6f c = si.calibration();
  c.topRows<3>() /= 4.4482216152605f;
  c.bottomRows<3>() /= 0.112984829027617f;
  GaugeModel lbf(c, {1'000'000, 1'000'000}, {1, 1}, si.offset_counts());
  Bench b({}, quick(), lbf);
  const auto& info = b.start();
  EXPECT_EQ(info.units, (UnitCodes{1, 1}));
  b.master.set_bias(si.offset_counts());
  const Wrench w = make_wrench(100, -200, 300, 10, -20, 30);
  b.device.set_sample(w);
  auto s = b.cycle();
  ASSERT_TRUE(s);
  expect_within(s->wrench, w, quantisation_bound(info.si_matrix));
}

TEST(AtiFtSensorMaster, BadConfigIsRefused) {
  auto net = hil::can::LoopbackNetwork::create();
  auto bus = net->endpoint();
  FtSensorMasterConfig c;
  c.calibration_index = 16;
  EXPECT_THROW(FtSensorMaster(*bus, c), AtiConfigError);
  c = {};
  c.base = 0x90;
  EXPECT_THROW(FtSensorMaster(*bus, c), AtiConfigError);
}
