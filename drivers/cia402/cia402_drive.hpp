// Device side: one emulated CiA 402 servo drive in Cyclic Synchronous
// Torque mode, on a hil::canopen::LocalNode (SDO server, PDOs, NMT,
// heartbeat, SYNC, EMCY) with the object dictionary of
// drive_object_dictionary.hpp. Used by the plant's emulated drives and by
// the `drive-emu` program.
//
// Application interface (ros2_control-style read/write at the cycle
// boundary). At every SYNC k, inside handle(SYNC, t_us):
//   1. the synchronous RPDO received after SYNC k-1 is written into the OD
//      (0x6040 runs the power state machine, 0x6071 is the new target);
//   2. the drive latches the target torque (clamped to ±0x6072, statusword
//      bit 11 while clamped) and completes a fault reaction / quick stop
//      (one period at zero torque);
//   3. the cycle callback runs: the physics owner reads applied_torque_nm()
//      (the torque to apply during [t_k, t_k+T]) and reports the state at
//      t_k with set_feedback(position, velocity, torque actual);
//   4. TPDO1 (position, velocity) goes out, then TPDO2 (statusword, torque
//      actual) if it changed.
// The physics owner never reads a clock. The time it integrates per SYNC is
// sync_period_s(): 0x1006 when a master (or the host's parameters) set it,
// a fixed step however the SYNCs are spaced; with 0x1006 = 0 (the default,
// as real drives ship: no period assumed) the time that really passed
// between the previous SYNC and this one, on the `t_us` time base.
// drive-emu integrates sync_period_s() backwards, [t_k-1, t_k] with the
// torque of SYNC k-1, before it reports the state at t_k; the plant
// integrates its own configured period forwards (plant/plant_host.hpp).
//
// Time and safety supervision. Every `t_us` / `now_us` argument is the
// host's supervision time base in microseconds, the same for handle() and
// process(). SYNC loss cannot be detected by code that only runs when a
// SYNC arrives, so the host must call process(now_us) between SYNCs from a
// time source: the plant calls it from a wall-clock watchdog thread or
// timer, drive-emu from its receive loop (1 ms receive timeout). The
// *safety supervision* runs on that wall clock; the *physics* never does.
// While the drive may produce torque (Operation enabled, Quick stop
// active) each of these sends it into fault reaction (torque zero at once,
// then Fault after one period: 0x1006, or with 0x1006 = 0 the last measured
// SYNC interval, 1 ms before two SYNCs were seen; a SYNC completes it
// sooner) with an EMCY:
//   - a heartbeat-consumer timeout (0x1016, e.g. the master 0x7F): 0x8130;
//   - the SYNC stream lost: more than 0x2000 × 0x1006 since the last SYNC
//     (or since Operation enabled was entered), e.g. 3 × 4 ms: a SYNC
//     exactly 12 ms after the last is in time, none by 12.001 ms faults.
//     Off when either is 0; 0x1006 defaults to 0, so a master that never
//     writes 0x1006 gets no SYNC supervision (CiA 301: 0x1006 = 0 is "not
//     used"; CANopenNode's CO_SYNC also supervises only with 0x1006 > 0).
//     0x8100, manufacturer byte 0 = 1;
//   - NMT stop / pre-operational / reset communication (PDOs stop): 0x8100,
//     manufacturer byte 0 = 2.
// raise_fault() injects plant faults (over-current 0x2310, encoder 0x7305,
// ...). A fault is cleared only by a fault reset (rising edge of
// controlword bit 7) once its cause is gone; the reset clears 0x603F and
// sends the EMCY error-reset message.
//
// TPDO2 (type 0xFF) is event-driven on a statusword change only
// (PdoEngine::set_event_trigger(2, 0x6041)): it carries the torque actual
// of that moment, but a torque that changes every cycle does not send it.
// If a master remaps TPDO2 without 0x6041, any change of its data sends it.
//
// Thread safety: every public method locks one internal (recursive) mutex,
// so a bus thread calling handle() and a watchdog thread calling process()
// may run concurrently. The callbacks run with that mutex held and may call
// the drive's methods.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/local_node.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"
#include "drivers/cia402/fault_codes.hpp"
#include "drivers/cia402/power_state_machine.hpp"
#include "drivers/cia402/scaling.hpp"

namespace hil::cia402 {

/// Counters for tests and logs.
struct DriveStatistics {
  std::uint64_t syncs = 0;
  std::uint32_t faults = 0;
  std::uint32_t fault_resets = 0;
  std::uint32_t clamped_cycles = 0;  ///< SYNCs at which the target exceeded 0x6072
  std::uint32_t ignored_controlwords = 0;  ///< commands illegal in the current state
};

class Cia402Drive {
 public:
  /// Called at each SYNC (step 3 above) with the drive locked.
  using CycleCallback = std::function<void(Cia402Drive&, const canopen::SyncEvent&)>;
  /// Called on every power state change (for logs).
  using StateCallback = std::function<void(PowerState from, PowerState to, int transition)>;
  /// Called when a fault is raised (code) - for logs.
  using FaultCallback = std::function<void(std::uint16_t code, PowerState state_before)>;

  /// Builds the OD from `params` and the LocalNode on `bus`. Sends nothing
  /// (call start()). Throws canopen::CanopenError / OdError on bad
  /// parameters (message names the value). Setup path.
  Cia402Drive(can::CanBus& bus, const DriveParameters& params = {});
  ~Cia402Drive();
  Cia402Drive(const Cia402Drive&) = delete;
  Cia402Drive& operator=(const Cia402Drive&) = delete;

  /// Boot: boot-up message, NMT Pre-operational, power state machine
  /// transitions 0 and 1 (Switch on disabled). Never throws.
  void start(std::uint64_t t_us);

  /// Processes one received frame at time `t_us`. True if it concerned this
  /// node. Never throws; cycle-safe.
  bool handle(const can::CanFrame& frame, std::uint64_t t_us);
  /// Timers and supervision (heartbeat producer/consumer, SYNC loss, fault
  /// reaction completion without SYNC, event TPDOs). Call between SYNCs,
  /// e.g. every 1 ms. Never throws.
  void process(std::uint64_t now_us);

  // ---- application interface (physics owner) ----

  /// The time step of the SYNC being handled, s (call it from the cycle
  /// callback): 0x1006 when it is non-zero; with 0x1006 = 0 the `t_us` that
  /// passed since the previous SYNC (canopen::SyncEvent::since_previous_us),
  /// 0 at the first SYNC after boot or an NMT reset. Cycle-safe.
  double sync_period_s() const;
  /// The torque to apply during the next period, N·m: the target torque
  /// latched at the last SYNC, clamped to ±0x6072, zero unless Operation
  /// enabled (zero in fault reaction and quick stop). Cycle-safe.
  double applied_torque_nm() const;
  /// Reports the state at this SYNC edge; converted to increments (0x6064),
  /// increments/s (0x606C) and per mille of 0x6076 (0x6077). Cycle-safe.
  void set_feedback(double position_rad, double velocity_rad_s, double torque_actual_nm);
  /// Reports the load-side encoder at this SYNC edge: 0x60E4:01 / 0x60E5:01
  /// in increments (/s) of DriveParameters::load_encoder_increments per
  /// revolution. Ignored by a drive without that encoder. Cycle-safe.
  void set_load_feedback(double position_rad, double velocity_rad_s);
  /// Injects a fault (over-current 0x2310, encoder 0x7305, ...): EMCY,
  /// 0x603F = code, fault reaction → Fault. `cause_persists`: the fault
  /// reset is refused until clear_fault_cause(), and the fault comes back
  /// after an NMT reset node (a hardware cause). Never throws.
  void raise_fault(std::uint16_t code, bool cause_persists = false);
  /// The persistent cause of a fault is gone. Never throws.
  void clear_fault_cause();
  /// Sets statusword bit 7 (warning). Never throws.
  void set_warning(bool warning);

  void set_cycle_callback(CycleCallback cb);
  void set_state_callback(StateCallback cb);
  void set_fault_callback(FaultCallback cb);

  // ---- observation ----
  PowerState state() const;
  std::uint16_t statusword() const;
  /// 0x603F: the code of the active fault, 0 when none.
  std::uint16_t error_code() const;
  canopen::NmtState nmt_state() const;
  /// Scaling from 0x6076 and 0x608F.
  DriveScaling scaling() const;
  DriveStatistics statistics() const;
  canopen::NodeId node_id() const;

  /// Direct access for tests and tools (lock with mutex() if other threads run).
  canopen::LocalNode& node() { return *node_; }
  canopen::ObjectDictionary& od() { return node_->od(); }
  std::recursive_mutex& mutex() const { return mutex_; }

 private:
  void on_controlword(std::uint16_t cw);
  void on_sync(const canopen::SyncEvent& sync);
  void on_nmt_state(canopen::NmtState previous, canopen::NmtState current);
  void on_nmt_reset(canopen::NmtReset kind);
  void on_heartbeat(const canopen::HeartbeatEvent& event);
  void enter_fault(std::uint16_t code, bool persists, std::uint8_t reason = 0);
  void note_transition(PowerState from, const TransitionResult& r);
  void latch_target();
  void update_outputs();  // statusword, torque actual when disabled, mode display
  bool torque_producing() const;
  std::uint64_t sync_timeout_us() const;
  std::uint64_t reaction_time_us() const;
  std::uint32_t cycle_period_us() const;  // 0x1006

  mutable std::recursive_mutex mutex_;
  DriveParameters params_;
  std::unique_ptr<canopen::LocalNode> node_;
  PowerStateMachine psm_;
  std::int16_t latched_target_permille_ = 0;
  bool clamped_ = false;
  bool halt_ = false;
  bool warning_ = false;
  std::uint16_t active_fault_ = 0;
  std::uint64_t last_sync_us_ = 0;
  std::uint64_t last_sync_interval_us_ = 0;     // SyncEvent::since_previous_us of the last SYNC
  std::uint64_t fault_reaction_start_us_ = 0;
  std::uint64_t last_now_us_ = 0;
  std::uint64_t sync_index_ = 0;                // SYNC frames seen (counted before the RPDO latch)
  std::uint64_t state_entered_sync_index_ = 0;  // sync_index_ at the last state change
  std::uint16_t last_controlword_ = 0;
  std::uint16_t persistent_fault_code_ = 0;
  bool refault_after_reset_ = false;  // a persistent fault cause survives NMT reset node
  DriveStatistics stats_;
  CycleCallback on_cycle_;
  StateCallback on_state_;
  FaultCallback on_fault_;
};

}  // namespace hil::cia402
