// The master brings the emulated module up over SDO on a loopback bus, then
// takes each SYNC's sample from TPDO1, converts it to N with the configured
// scaling, follows EMCY and heartbeat, and refuses a node that is not a
// CiA 401 analogue input module.
#include "drivers/cia401/analog_input_master.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "analog_bench.hpp"
#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/local_node.hpp"
#include "drivers/canopen/pdo_mapping.hpp"

namespace hil::cia401 {
namespace {

using testing::AnalogBench;
using testing::RealtimeModule;

constexpr std::uint8_t kNode = 3;

/// Feeds the master every frame until `done()` or 1 s passed.
template <class Done>
bool receive_until(AnalogBench& b, AnalogInputMaster& m, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto f = b.master_bus->receive_frame(std::chrono::milliseconds(5))) m.handle(f->frame, 0);
    if (done()) return true;
  }
  return false;
}

void send_sync(AnalogBench& b) {
  b.master_bus->send(can::CanFrame::classic(0x080, std::initializer_list<std::uint8_t>{}));
}

TEST(AnalogInputMaster, BringsTheModuleUpAndReadsTheSampleOfEachSync) {
  AnalogBench b;
  b.module->set_input_codes({0, 0, 0});
  RealtimeModule rt(b);
  AnalogInputMaster m(*b.master_bus, {.node_id = kNode, .module_heartbeat_ms = 20});
  m.configure();
  {
    std::lock_guard lock(b.module->mutex());
    const auto& od = b.module->node().od();
    EXPECT_EQ(od.get<std::uint16_t>(canopen::od::kProducerHeartbeatTime, 0), 20);
    EXPECT_EQ(od.get<std::uint8_t>(canopen::od::kTpdoMapping, 0), 3);
    EXPECT_EQ(od.get<std::uint32_t>(canopen::od::kTpdoMapping, 2), 0x64010210u);
    EXPECT_EQ(od.get<std::uint8_t>(canopen::od::kTpdoCommunication, 2), 1);
    EXPECT_EQ(od.get<std::uint32_t>(canopen::od::kTpdoCommunication + 1, 1) & canopen::cob::kInvalidBit,
              canopen::cob::kInvalidBit);
  }
  b.master_bus->send(canopen::make_nmt_frame(canopen::NmtCommand::kStart, kNode));
  ASSERT_TRUE(receive_until(b, m, [&] {
    return m.state().nmt_state == canopen::NmtState::kOperational;
  })) << "the module's heartbeat says Operational";

  b.module->set_input_codes({512, -1024, 2000});
  m.begin_cycle();
  send_sync(b);
  ASSERT_TRUE(receive_until(b, m, [&] { return m.state().fresh; }));
  EXPECT_EQ(m.state().codes, (std::array<std::int16_t, 3>{512, -1024, 2000}));

  b.module->set_input_codes({-7, 8, -9});
  m.begin_cycle();
  EXPECT_FALSE(m.state().fresh);
  send_sync(b);
  ASSERT_TRUE(receive_until(b, m, [&] { return m.state().fresh; }));
  EXPECT_EQ(m.state().codes, (std::array<std::int16_t, 3>{-7, 8, -9}));
  EXPECT_EQ(m.state().samples, 2u);
}

TEST(AnalogInputMaster, FollowsTheOverRangeEmcyAndItsReset) {
  AnalogBench b;
  RealtimeModule rt(b);
  AnalogInputMaster m(*b.master_bus, {.node_id = kNode});
  m.configure();
  b.module->set_inputs({0.0, 0.0, -10.0});  // channel 3 at the lower rail
  ASSERT_TRUE(receive_until(b, m, [&] { return m.state().over_range; }));
  EXPECT_EQ(m.state().emcy_code, kEmcyInputOverRange);
  EXPECT_EQ(m.state().over_range_mask, 0x04);
  b.module->set_inputs({0.0, 0.0, -9.0});
  ASSERT_TRUE(receive_until(b, m, [&] { return !m.state().over_range; }));
  EXPECT_EQ(m.state().emcy_code, 0);
}

TEST(AnalogInputMaster, IgnoresAShortTpdoAndOtherNodesFrames) {
  AnalogBench b;
  AnalogInputMaster m(*b.master_bus, {.node_id = kNode});
  EXPECT_TRUE(m.handle(can::CanFrame::classic(0x183, {0x10, 0x00, 0x20, 0x00}), 0));
  EXPECT_FALSE(m.state().fresh);
  EXPECT_FALSE(m.handle(can::CanFrame::classic(0x184, {0x10, 0, 0x20, 0, 0x30, 0}), 0));
  EXPECT_TRUE(m.handle(can::CanFrame::classic(0x183, {0x10, 0, 0x20, 0, 0xF0, 0xFF}), 7));
  EXPECT_EQ(m.state().codes, (std::array<std::int16_t, 3>{1, 2, -1}));
  EXPECT_EQ(m.state().last_tpdo_us, 7u);
}

/// A node with an arbitrary device type, run in a thread.
class OtherNode {
 public:
  OtherNode(AnalogBench& b, std::uint32_t device_type) : bus_(b.net->endpoint()) {
    canopen::ObjectDictionary od;
    canopen::CommunicationParameters comm;
    comm.node_id = kNode;
    comm.device_type = device_type;
    canopen::add_communication_objects(od, comm);
    node_ = std::make_unique<canopen::LocalNode>(*bus_, std::move(od),
                                                 canopen::LocalNodeConfig{.node_id = kNode});
    node_->start(0);
    thread_ = std::thread([this] {
      while (!stop_) {
        if (auto f = bus_->receive_frame(std::chrono::microseconds(200))) node_->handle(f->frame, 0);
      }
    });
  }
  ~OtherNode() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::unique_ptr<can::LoopbackBus> bus_;
  std::unique_ptr<canopen::LocalNode> node_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(AnalogInputMaster, RefusesANodeThatIsNotACia401AnalogInputModule) {
  {
    AnalogBench b;
    OtherNode drive(b, 0x00020192);  // a CiA 402 servo drive
    AnalogInputMaster m(*b.master_bus, {.node_id = kNode});
    try {
      m.configure();
      FAIL() << "a CiA 402 drive was accepted";
    } catch (const AnalogInputError& e) {
      EXPECT_NE(std::string(e.what()).find("0x00020192"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("CiA 401"), std::string::npos) << e.what();
      EXPECT_EQ(e.node(), kNode);
      EXPECT_EQ(e.code(), make_error_code(Errc::kDevice));
    }
  }
  {
    AnalogBench b;
    OtherNode digital(b, 0x00010191);  // CiA 401, digital inputs only
    AnalogInputMaster m(*b.master_bus, {.node_id = kNode});
    EXPECT_THROW(m.configure(), AnalogInputError);
  }
}

TEST(AnalogInputMaster, ReportsAMissingModuleByItsBootUpId) {
  AnalogBench b;
  AnalogInputMaster m(*b.master_bus,
                      {.node_id = kNode, .boot_timeout = std::chrono::milliseconds(50)});
  try {
    m.configure();
    FAIL();
  } catch (const AnalogInputError& e) {
    EXPECT_NE(std::string(e.what()).find("0x703"), std::string::npos) << e.what();
  }
}

TEST(AnalogInputMasterConfig, RefusesBadValuesNamingThem) {
  EXPECT_THROW(AnalogInputMasterConfig{.node_id = 0}.validate(), AnalogInputError);
  EXPECT_THROW((AnalogInputMasterConfig{.node_id = 5, .master_node_id = 5}.validate()),
               AnalogInputError);
  AnalogInputMasterConfig c;
  c.tpdo1_transmission_type = 0xFF;
  EXPECT_THROW(c.validate(), AnalogInputError);
}

TEST(ForceScaling, ConvertsCountsToNewtonsPerAxisWithOffsets) {
  // 19.62 N rated over 2000 counts (an amplifier giving 9.77 V at the rating).
  ForceScaling s;
  s.newton_per_count = {19.62 / 2000.0, 19.62 / 2000.0, -0.01};
  s.offset_counts = {12.0, -3.0, 0.5};
  s.validate();
  const auto f = s.force_n({2012, -3, 100});
  EXPECT_NEAR(f[0], 19.62, 1e-12);
  EXPECT_NEAR(f[1], 0.0, 1e-12);
  EXPECT_NEAR(f[2], -0.995, 1e-12);
}

TEST(ForceScaling, RefusesAZeroOrNonFiniteFactorNamingTheAxis) {
  ForceScaling s;  // no calibration given
  try {
    s.validate();
    FAIL();
  } catch (const ForceScalingError& e) {
    EXPECT_NE(std::string(e.what()).find("x"), std::string::npos);
    EXPECT_EQ(e.code(), make_error_code(Errc::kConfig));
  }
  s.newton_per_count = {1.0, 1.0, std::nan("")};
  EXPECT_THROW(s.validate(), ForceScalingError);
  s.newton_per_count = {1.0, 1.0, 1.0};
  s.offset_counts[1] = INFINITY;
  EXPECT_THROW(s.validate(), ForceScalingError);
}

}  // namespace
}  // namespace hil::cia401
