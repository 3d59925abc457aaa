// The emulated cell on the bus: the Cell's physics behind the devices of its
// device list (drivers/cell): one CiA 402 drive per joint (the Pagilla cell:
// nodes 1 and 2) and the force sensor of its kind, all on one CanBus:
//   - "ati_netcanoem": an ATI Net CAN OEM board at devices.sensor_base
//     (default 0x01), polled (READ_SG) or streaming;
//   - "cia401_analog": a 3-axis sensor's analogue outputs on a CiA 401
//     analogue input module (drivers/cia401) at devices.sensor_node_id
//     (the five-bar: node 3): input k = F_k (S, Cell::ft_sample) ·
//     devices.sensor_volts_per_newton, quantised and clamped by its ±10 V
//     12-bit A/D (EMCY 0x3000 while over range); TPDO1 at every SYNC.
//
// On each SYNC k (docs/design/cycle.md), in this order:
//   1. the sensor is given the wrench sampled at t_k (Cell::ft_sample;
//      the CiA 401 module: its three inputs);
//   2. each drive handles the SYNC: it latches the RPDO received after
//      SYNC k−1 (its cycle callback stores applied_torque_nm() as τ_j and
//      reports the drive sample at t_k: position, velocity, torque actual),
//      then sends TPDO k;
//   3. the sensor handles the SYNC: it takes its sample (and streams it
//      when streaming is on; a READ_SG after SYNC k is answered with it);
//   4. the cell integrates [t_k, t_k + T] with τ, T = the drives' 0x1006
//      once a master wrote it (our controller does), else the configured
//      plant period (pacing.period_s). The drives start with 0x1006 = 0, as
//      real drives ship: a master that never writes it gets no SYNC
//      supervision and the same deterministic physics at any SYNC spacing.
// The physics never reads a clock. `t_us` / `now_us` arguments are only the
// drives' safety supervision time base (heartbeat consumer, SYNC loss), which
// the program takes from a wall clock and tests from a counter.
//
// One exception, after the master is gone (docs/safety.md): a real arm does
// not stop when its controller dies, so once the owner knows the master is
// lost under realtime pacing it calls advance_without_sync(), and the cell
// keeps time on that supervision clock: period n after the last SYNC starts
// at its t_us + n·T and is integrated with the torque each drive applied
// then (the torque latched at the last SYNC; zero from the instant a drive
// faulted), so truth.csv shows the drives' own reaction.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "drivers/ati/ft_sensor_device.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/cia401/analog_input_module.hpp"
#include "drivers/cia402/cia402_drive.hpp"
#include "plant/cell.hpp"

namespace hil::plant {

/// A drive's fault reaction, as it happened (plant time).
struct DriveFaultEvent {
  std::size_t joint = 0;       ///< index in the device list
  std::uint8_t node_id = 0;
  std::uint16_t code = 0;      ///< the EMCY error code (0x8100 SYNC loss, 0x8130 heartbeat, ...)
  double t_s = 0.0;            ///< plant time when it faulted
  std::uint64_t t_us = 0;      ///< supervision time when it faulted (the `now_us` it was detected at)
};

struct PlantHostStats {
  std::uint64_t syncs = 0;             ///< SYNCs integrated
  std::uint64_t bad_periods = 0;       ///< SYNCs with a 0x1006 that is not a whole number of steps
  double bad_period_s = 0.0;           ///< the first such 0x1006 [s]
  /// Drive faults in order (the first kMaxFaultEvents); the cycle only
  /// records them, the owner logs them after the run.
  static constexpr std::size_t kMaxFaultEvents = 16;
  std::array<DriveFaultEvent, kMaxFaultEvents> faults{};
  std::size_t fault_count = 0;         ///< all faults (may exceed kMaxFaultEvents)
  /// Periods integrated by advance_without_sync() (the master lost).
  std::uint64_t periods_without_sync = 0;
};

class PlantHost {
 public:
  /// Builds the cell and the devices on `bus` (which must outlive the
  /// host). Throws PlantError / canopen / ati configuration errors naming
  /// the bad value. Setup path.
  PlantHost(can::CanBus& bus, const PlantConfig& config);

  /// Boot-up of the drives and a CiA 401 sensor module (boot-up messages,
  /// NMT pre-operational). Never throws.
  void start(std::uint64_t t_us);
  /// One received frame. Never throws; cycle-safe. A SYNC latches the
  /// torques and the samples (TPDOs and a streamed wrench go out at once)
  /// and leaves the period [t_k, t_k + T] pending; a SYNC that finds the
  /// previous period still pending integrates it first.
  void handle(const can::CanFrame& frame, std::uint64_t t_us);
  /// True between a SYNC and integrate_pending().
  bool integration_pending() const noexcept { return pending_; }
  /// A polled sensor has not yet had a request since the last SYNC: the
  /// owner may wait a little for the READ_SG and answer it before
  /// integrating, so the controller is not kept waiting for the physics.
  bool awaiting_sensor_request() const noexcept;
  /// Integrates the pending period with the torques latched at its SYNC
  /// (no-op if none). Where it runs between frames changes nothing in the
  /// physics: the inputs were fixed at SYNC. Never throws.
  void integrate_pending();
  /// The owner's loop: integrates the pending period once it is due, i.e.
  /// the polled sensor's request was answered or plant.sensor_request_wait_s
  /// has passed since the SYNC (its `t_us` in handle()). True if it ran.
  bool integrate_if_due(std::uint64_t now_us);
  /// Microseconds until the pending period is due (0: due now), or
  /// UINT64_MAX with none pending: a receive timeout for the owner's loop.
  std::uint64_t us_until_due(std::uint64_t now_us) const noexcept;
  /// Drive supervision and the CiA 401 module's timers (heartbeat) between
  /// frames (call about every 1 ms). Never throws.
  void process(std::uint64_t now_us);
  /// The master is gone (the owner was told so; realtime pacing only): the
  /// pending period, if any, then the next period after the last SYNC whose
  /// start (last SYNC's t_us + n·T, T = 0x1006) is at or before `now_us`,
  /// with drive j's torque = its torque latched at the last SYNC, or its own
  /// applied torque (zero in fault reaction and Fault) if it faulted after
  /// that SYNC and no later than the period's start; brakes likewise. One
  /// period per call, so the owner's loop keeps serving the bus and the
  /// supervision in between; a SYNC restarts the count. Returns true if it
  /// integrated one. Nothing before the first SYNC. Never throws; cycle-safe.
  bool advance_without_sync(std::uint64_t now_us);

  /// Both drives are NMT Stopped (the master ended the run).
  bool drives_stopped() const;

  Cell& cell() noexcept { return cell_; }
  const Cell& cell() const noexcept { return cell_; }
  cia402::Cia402Drive& drive(std::size_t j) noexcept { return *drives_[j]; }
  /// The ATI board (only for devices.sensor_kind = "ati_netcanoem").
  ati::FtSensorDevice& sensor() noexcept { return *sensor_; }
  /// The CiA 401 module, or nullptr unless devices.sensor_kind = "cia401_analog".
  cia401::AnalogInputModule* analog_module() noexcept { return analog_.get(); }
  /// The module's three inputs [V] for a force sample (S frame): F · volts
  /// per newton. Cycle-safe.
  cia401::ChannelVolts analog_inputs_v(const FtSample& sample) const noexcept;
  const PlantHostStats& stats() const noexcept { return stats_; }

 private:
  void on_sync();
  void start_sensor(const PlantConfig& config);
  double period_s() const noexcept;  // 0x1006, or the configured period when 0
  // Drive j's torque and brake for a period starting at t_us without a SYNC.
  bool faulted_since_sync(std::size_t j, std::uint64_t t_us) const noexcept;
  bool pending_ = false;
  bool seen_sync_ = false;
  std::uint64_t periods_since_sync_ = 0;  // advance_without_sync() periods since the last SYNC
  std::uint64_t supervision_now_us_ = 0;  // the t_us / now_us last given (a fault's time)
  bool sensor_streaming_ = false;
  std::uint64_t sync_us_ = 0;          // t_us of the pending SYNC
  std::uint64_t request_wait_us_ = 0;  // plant.sensor_request_wait_s
  std::uint64_t sensor_requests_at_sync_ = 0;

  can::CanBus& bus_;
  Cell cell_;
  std::vector<std::unique_ptr<cia402::Cia402Drive>> drives_;  // one per joint, devices.list order
  std::unique_ptr<ati::FtSensorDevice> sensor_;         // kAtiNetCanOem
  std::unique_ptr<cia401::AnalogInputModule> analog_;  // kCia401AnalogInput
  double volts_per_newton_ = 0.0;
  std::vector<double> tau_nm_;
  std::vector<bool> brakes_;  // drive j has a holding brake (devices.list)
  std::vector<bool> brake_engaged_at_sync_;  // drive j's brake at the last SYNC
  // Drive j's first fault after the last SYNC (supervision time); UINT64_MAX: none.
  std::vector<std::uint64_t> fault_since_sync_us_;
  PlantHostStats stats_;
};

/// Drive parameters of joint j (0 base, 1 elbow) from the configuration.
cia402::DriveParameters drive_parameters(const PlantConfig& config, std::size_t j);

}  // namespace hil::plant
