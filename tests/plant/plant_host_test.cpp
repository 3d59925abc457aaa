// The emulated cell on an in-process loopback bus, driven by a scripted
// master through the real wire protocols (no kernel CAN needed).
#include "plant/plant_host.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "drivers/ati/protocol.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "scripted_master.hpp"

namespace hil::plant {
namespace {

using namespace hil::plant::testing;

struct Rig {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create();
  std::unique_ptr<can::LoopbackBus> plant_bus = net->endpoint();
  std::unique_ptr<can::LoopbackBus> master_bus = net->endpoint();
  std::unique_ptr<PlantHost> host;
  std::uint64_t t_us = 0;
  std::unique_ptr<ScriptedMaster> master;

  /// Where the pending period is integrated: as plant/app/main.cpp does
  /// (once the queue is empty), or at once after each SYNC.
  enum class Integrate { kWhenIdle, kRightAfterSync };
  Integrate when = Integrate::kWhenIdle;
  /// Supervision time between two SYNCs, and whether process() runs every
  /// 1 ms in between (as the plant's receive loop does) or only at SYNC.
  std::uint64_t sync_spacing_us = 4000;
  bool process_every_ms = false;

  explicit Rig(const PlantConfig& c, Integrate w = Integrate::kWhenIdle) : when(w) {
    host = std::make_unique<PlantHost>(*plant_bus, c);
    host->start(0);
    master = std::make_unique<ScriptedMaster>(*master_bus, [this] { pump(); }, std::chrono::milliseconds(2000));
  }
  void pump() {
    while (auto rf = plant_bus->receive_frame(std::chrono::microseconds(0))) {
      if (rf->frame.id == 0x080) {  // supervision time: sync_spacing_us per SYNC
        for (std::uint64_t u = 1000; process_every_ms && u < sync_spacing_us; u += 1000) host->process(t_us + u);
        t_us += sync_spacing_us;
      }
      host->handle(rf->frame, t_us);
      if (when == Integrate::kRightAfterSync) host->integrate_pending();
    }
    host->integrate_pending();
    host->process(t_us);
  }
};

PlantConfig free_config() {
  PlantConfig c;
  c.robot.pagilla.coulomb_friction_nm = {0.0, 0.0};
  c.robot.pagilla.viscous_friction_nm_s_per_rad = {0.0, 0.0};
  c.devices.sensor.noise_n = 0.0;
  c.devices.sensor.noise_nm = 0.0;
  return c;
}

TEST(PlantHost, HeldElbowTorqueMovesTheArmAsTheDynamicsSay) {
  PlantConfig c = free_config();
  Rig rig(c);
  ASSERT_TRUE(rig.master->set_sync_timeout_factor(0));  // the same script as over vcan
  rig.master->enable();
  const MasterReading r0 = rig.master->cycle(0x0F, 0, 50);  // 50 ‰ of 40 N·m = 2 N·m on the elbow
  ASSERT_TRUE(r0.have_tpdo[0] && r0.have_tpdo[1]);
  MasterReading r;
  const int n = 25;  // 0.1 s
  for (int k = 0; k < n; ++k) r = rig.master->cycle(0x0F, 0, 50);
  ASSERT_TRUE(r.have_tpdo[1]);
  EXPECT_EQ(r.statusword[1] & 0x6F, 0x27) << "Operation enabled";
  // q̈ = M(q0)⁻¹ τ (Eq. 41, p = 3.25, 0.12, 0.20), from rest; the torque acts
  // one period after it is sent and rises with the 1 ms lag.
  const double q2 = c.robot.q0_rad[1], c2 = std::cos(q2);
  Eigen::Matrix2d M;
  M << 3.25 + 0.4 * c2, 0.12 + 0.2 * c2, 0.12 + 0.2 * c2, 0.12;
  const Eigen::Vector2d qdd = M.inverse() * Eigen::Vector2d(0.0, 2.0);
  const double t = n * 0.004 - 0.001;  // lag
  const double dq2 = counts_to_rad(r.position_counts[1]) - counts_to_rad(r0.position_counts[1]);
  EXPECT_NEAR(dq2, 0.5 * qdd(1) * t * t, 0.1 * std::abs(0.5 * qdd(1) * t * t));
  // (q1 is not checked: its start acceleration is tiny, and the centripetal
  // term q̇2² p3 s2 dominates it within a few periods.)
  // TPDO velocity: increments/s of the last period.
  EXPECT_NEAR(counts_to_rad(r.velocity_counts_per_s[1]), qdd(1) * t, 0.1 * std::abs(qdd(1) * t));
}

TEST(PlantHost, PressingTorqueReadsBackAsTheContactForce) {
  PlantConfig c = free_config();
  c.workpiece.friction_mu = 0.0;
  const Eigen::Vector2d q0 = ik(0.0, 0.55 - c.tool.radius_m);  // touching the true surface
  c.robot.q0_rad = {q0(0), q0(1)};
  Rig rig(c);
  rig.master->enable();
  const Eigen::Matrix2d J = jacobian(q0(0), q0(1));
  const Eigen::Vector2d tau = J.transpose() * Eigen::Vector2d(0.0, 20.0);  // 20 N into the surface
  const auto p1 = static_cast<std::int16_t>(std::lround(tau(0) / 245.0 * 1000.0));
  const auto p2 = static_cast<std::int16_t>(std::lround(tau(1) / 40.0 * 1000.0));
  MasterReading r;
  for (int k = 0; k < 150; ++k) r = rig.master->cycle(0x0F, p1, p2);
  ASSERT_TRUE(r.have_sg);
  const Eigen::Vector2d tau_sent(p1 * 0.245, p2 * 0.040);
  const Eigen::Vector2d f_expected = -(J.transpose().inverse() * tau_sent);  // reaction on the tool
  const double q1 = counts_to_rad(r.position_counts[0]), q2 = counts_to_rad(r.position_counts[1]);
  const Eigen::Matrix<double, 6, 1> w = wrench_from_gauges(r.gauges);
  const double a = q1 + q2;  // sensor frame S = link 2
  const Eigen::Vector2d f_W(std::cos(a) * w(0) - std::sin(a) * w(1), std::sin(a) * w(0) + std::cos(a) * w(1));
  EXPECT_NEAR(f_W.y(), f_expected.y(), 0.5) << "normal force through the ATI protocol";
  EXPECT_NEAR(f_W.x(), f_expected.x(), 0.5);
  EXPECT_NEAR(rig.host->cell().normal_contact_force_n(), -f_expected.y(), 0.2);
}

TEST(PlantHost, TwoRunsPutTheSameFramesOnTheBus) {
  auto run = [] {
    PlantConfig c;  // default friction and sensor noise on
    Rig rig(c);
    rig.master->enable();
    for (int k = 0; k < 100; ++k) rig.master->cycle(0x0F, static_cast<std::int16_t>(k % 7 - 3), 40);
    return rig.master->log();
  };
  const std::string a = run(), b = run();
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

TEST(PlantHost, WhenThePeriodIsIntegratedChangesNoFrame) {
  // The main loop answers READ_SG before integrating; the inputs of the
  // period are fixed at SYNC, so the bus must carry the same bytes as when
  // the period is integrated the moment SYNC arrives.
  auto run = [](Rig::Integrate when) {
    PlantConfig c;
    Rig rig(c, when);
    rig.master->enable();
    for (int k = 0; k < 100; ++k) rig.master->cycle(0x0F, static_cast<std::int16_t>(k % 7 - 3), 40);
    return rig.master->log();
  };
  const std::string a = run(Rig::Integrate::kWhenIdle), b = run(Rig::Integrate::kRightAfterSync);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

// Issue 14: a master that never writes 0x1006 (this scripted master never
// does) and spaces its SYNCs 100 ms apart. The plant's drives ship with
// 0x1006 = 0 as real drives do, so nothing supervises the SYNC spacing, and
// the cell integrates its configured period (pacing.period_s, 4 ms) per
// SYNC: the bus carries the same frames as with SYNCs 4 ms apart.
TEST(PlantHost, AMasterThatNeverWrites1006GetsTheConfiguredPeriodAtAnySyncSpacing) {
  struct Run {
    std::string log;
    double time_s = 0.0;
    std::uint64_t syncs = 0;
    std::size_t faults = 0;
    std::uint32_t cycle_period_us[2]{};
  };
  auto run = [](std::uint64_t spacing_us) {
    PlantConfig c;
    Rig rig(c);
    rig.sync_spacing_us = spacing_us;
    rig.process_every_ms = true;
    rig.master->enable();
    for (int k = 0; k < 50; ++k) rig.master->cycle(0x0F, 20, 40);  // 4.9 and 1.6 N·m
    Run r{rig.master->log(), rig.host->cell().time_s(), rig.host->stats().syncs, rig.host->stats().fault_count, {}};
    for (std::size_t j = 0; j < 2; ++j) r.cycle_period_us[j] = rig.host->drive(j).od().get<std::uint32_t>(0x1006, 0);
    return r;
  };
  const Run fast = run(4'000), slow = run(100'000);
  EXPECT_EQ(slow.faults, 0u) << "no SYNC-loss fault at 100 ms spacing";
  EXPECT_EQ(slow.log.find("\n81#"), std::string::npos) << "no EMCY from node 1";
  EXPECT_EQ(slow.log.find("\n82#"), std::string::npos) << "no EMCY from node 2";
  EXPECT_EQ(slow.cycle_period_us[0], 0u);
  EXPECT_EQ(slow.cycle_period_us[1], 0u);
  EXPECT_EQ(slow.syncs, 53u);
  EXPECT_NEAR(slow.time_s, 53 * 0.004, 1e-12) << "4 ms per SYNC, not 100 ms";
  EXPECT_GT(fast.log.size(), 1000u);
  EXPECT_EQ(slow.log, fast.log);
}

TEST(PlantHost, SyncLeavesThePeriodPendingUntilTheSensorRequestIsAnswered) {
  PlantConfig c;
  auto net = can::LoopbackNetwork::create();
  auto plant_bus = net->endpoint();
  auto master_bus = net->endpoint();
  PlantHost host(*plant_bus, c);
  host.start(0);
  EXPECT_FALSE(host.integration_pending());
  host.handle(can::CanFrame::classic(0x080, {}), 4000);
  EXPECT_TRUE(host.integration_pending());
  EXPECT_TRUE(host.awaiting_sensor_request());
  EXPECT_DOUBLE_EQ(host.cell().time_s(), 0.0);
  // READ_SG (opcode 0x0, no data) on the sensor's request ID: answered now.
  EXPECT_EQ(host.us_until_due(5000), 1000u);  // plant.sensor_request_wait_s = 2 ms after the SYNC
  EXPECT_FALSE(host.integrate_if_due(5000));
  host.handle(ati::encode_request(ati::kCellBase, ati::Opcode::kReadSg), 4100);
  EXPECT_FALSE(host.awaiting_sensor_request());
  EXPECT_EQ(host.us_until_due(4100), 0u);  // answered: due at once
  EXPECT_TRUE(host.integration_pending());
  int replies = 0;
  while (auto rf = master_bus->receive_frame(std::chrono::microseconds(0)))
    if ((rf->frame.id == 0x010 || rf->frame.id == 0x011) && rf->frame.length > 0) ++replies;
  EXPECT_EQ(replies, 2) << "both reply frames out before the physics ran";
  host.integrate_pending();
  EXPECT_FALSE(host.integration_pending());
  EXPECT_NEAR(host.cell().time_s(), c.sim.period_s, 1e-12);
  EXPECT_EQ(host.us_until_due(5000), std::numeric_limits<std::uint64_t>::max());  // nothing pending
  // A SYNC that finds a period pending integrates it first.
  host.handle(can::CanFrame::classic(0x080, {}), 8000);
  host.handle(can::CanFrame::classic(0x080, {}), 12000);
  EXPECT_NEAR(host.cell().time_s(), 2 * c.sim.period_s, 1e-12);
  EXPECT_EQ(host.stats().syncs, 2u);
  // No request after this SYNC: due once the wait has passed.
  EXPECT_FALSE(host.integrate_if_due(13999));
  EXPECT_TRUE(host.integrate_if_due(14000));
  EXPECT_NEAR(host.cell().time_s(), 3 * c.sim.period_s, 1e-12);
}

// Records the elbow's torque command of every truth row.
struct ElbowTorqueRows final : TruthSink {
  std::vector<std::pair<double, double>> rows;  // t_s, tau2_command_nm
  void record(const TruthSample& s) noexcept override { rows.emplace_back(s.t_s, s.tau_command_nm[1]); }
};

// The master stops sending (killed): told so, the cell keeps time on the
// supervision clock, one 4 ms period per 4 ms, with the torque the drive
// applies: the last SYNC's 2 N·m until its SYNC-loss supervision (0x2000 = 3,
// the drive's default, × 0x1006 = 4 ms, as the master wrote it: 12 ms) sends
// it into fault reaction, zero after.
// The same whether the periods are integrated as they fall due or caught up
// after the supervision has already fired (the owner learnt late).
void expect_torque_held_then_off(bool catch_up) {
  PlantConfig c = free_config();
  Rig rig(c);
  ASSERT_TRUE(rig.master->set_cycle_period_us(4000));  // SYNC supervision on: 3 × 4 ms
  rig.master->enable();
  for (int k = 0; k < 10; ++k) rig.master->cycle(0x0F, 0, 50);  // 50 ‰ of 40 N·m = 2 N·m on the elbow
  ElbowTorqueRows truth;
  rig.host->cell().set_truth_sink(&truth);
  const std::uint64_t last_sync_us = rig.t_us;
  const double t_end_s = rig.host->cell().time_s();  // the last SYNC's period, integrated
  EXPECT_FALSE(rig.host->advance_without_sync(last_sync_us + 3999)) << "the next period starts 4 ms after the SYNC";
  int periods = 0;
  const std::uint64_t end_us = last_sync_us + 40'000;
  for (std::uint64_t t = last_sync_us + 1000; t <= end_us; t += 1000) {
    rig.host->process(t);
    if (!catch_up) periods += rig.host->advance_without_sync(t);
  }
  if (catch_up)
    while (rig.host->advance_without_sync(end_us)) ++periods;
  rig.host->cell().set_truth_sink(nullptr);
  EXPECT_EQ(periods, 10);  // starts at +4, +8, ..., +40 ms
  EXPECT_NEAR(rig.host->cell().time_s(), t_end_s + 10 * 0.004, 1e-9);
  ASSERT_GE(rig.host->stats().fault_count, 2u);
  EXPECT_EQ(rig.host->stats().faults[0].code, 0x8100) << "SYNC loss";
  // Period n covers plant time (t_end + (n − 1) T, t_end + n T] and starts
  // at last SYNC + n T: n = 1, 2 start before the 12 ms supervision fires,
  // n >= 4 after it (n = 3 starts at 12 ms, at the detection's edge).
  int held = 0, off = 0;
  for (const auto& [t_s, tau_nm] : truth.rows) {
    const double n = std::ceil((t_s - t_end_s) / 0.004 - 1e-9);
    if (n <= 2) {
      EXPECT_NEAR(tau_nm, 2.0, 1e-9) << "t = " << t_s;
      ++held;
    } else if (n >= 4) {
      EXPECT_EQ(tau_nm, 0.0) << "t = " << t_s;
      ++off;
    }
  }
  EXPECT_EQ(held, 8);  // 1 ms truth rows
  EXPECT_EQ(off, 28);
}

TEST(PlantHost, WithTheMasterLostTheCellKeepsTimeAndShowsTheDrivesTorqueOff) {
  expect_torque_held_then_off(false);
}

TEST(PlantHost, WithTheMasterLostTheCellCatchesUpWithTheTorqueEachPeriodHad) {
  expect_torque_held_then_off(true);
}

TEST(PlantHost, WithoutTheMasterLostNothingAdvancesBetweenSyncs) {
  PlantConfig c = free_config();
  Rig rig(c);
  rig.master->enable();
  rig.master->cycle(0x0F, 0, 50);
  const double t_s = rig.host->cell().time_s();
  for (std::uint64_t t = rig.t_us; t <= rig.t_us + 40'000; t += 1000) rig.host->process(t);
  EXPECT_EQ(rig.host->cell().time_s(), t_s);
  EXPECT_EQ(rig.host->stats().periods_without_sync, 0u);
}

}  // namespace
}  // namespace hil::plant
