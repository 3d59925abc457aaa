// drive-emu's load on its drive, SYNC by SYNC. At SYNC k (from the drive's
// cycle callback, the drive locked), on_sync():
//   1. advances the load over the period that ended at SYNC k, [t_k-1, t_k],
//      with the torque the drive applied in it (latched at SYNC k-1), for
//      Δt = Cia402Drive::sync_period_s(): 0x1006 when a master or
//      `--period-s` set it, else (0x1006 = 0, the default) the time that
//      really passed between the two SYNCs;
//   2. reports the state at t_k (0x6064, 0x606C: TPDO1 of SYNC k) and the
//      torque latched at SYNC k as torque actual (0x6077);
//   3. holds that torque until the next SYNC.
// With a fixed 0x1006 this is the same sequence of states as integrating
// [t_k, t_k + 0x1006] right after SYNC k. A fault between two SYNCs zeroes
// the drive's torque at once; the load sees it from the next SYNC on.
#pragma once

#include <cstdint>

#include "drivers/canopen/sync.hpp"
#include "drivers/cia402/cia402_drive.hpp"
#include "tools/drive-emu/load_model.hpp"

namespace hil::drive_emu {

class SyncedLoad {
 public:
  /// Throws std::invalid_argument naming the value (Load::validate).
  SyncedLoad(const Load& load, const LoadState& initial) : load_(load), state_(initial) {
    load_.validate();
  }

  /// Steps 1-3 above. Call from the drive's cycle callback. Never throws.
  void on_sync(cia402::Cia402Drive& drive) {
    const double dt_s = drive.sync_period_s();
    if (dt_s > 0.0) state_ = load_.advance(state_, held_torque_nm_, dt_s);
    held_torque_nm_ = drive.applied_torque_nm();
    drive.set_feedback(state_.position_rad, state_.velocity_rad_s, held_torque_nm_);
    ++syncs_;
  }

  /// The state at the last SYNC.
  const LoadState& state() const noexcept { return state_; }
  /// The torque held since the last SYNC, N·m.
  double held_torque_nm() const noexcept { return held_torque_nm_; }
  std::uint64_t syncs() const noexcept { return syncs_; }

 private:
  Load load_;
  LoadState state_;
  double held_torque_nm_ = 0.0;
  std::uint64_t syncs_ = 0;
};

}  // namespace hil::drive_emu
