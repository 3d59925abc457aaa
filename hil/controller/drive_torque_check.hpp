// Controller-side check of a drive's torque actual 0x6077 against the
// target torques the controller sent: a target altered on the way within
// ±0x6072 (so the drive does not flag it in statusword bit 11,
// drive_state_check.hpp) shows as a torque the controller never commanded.
//
// The timing (docs/design/cycle.md): the RPDO written in cycle n is latched
// at SYNC n+1 and applied during [t_{n+1}, t_{n+2}]; the torque actual the
// drive reports at SYNC k is its motor torque at t_k, which followed the
// target latched at SYNC k−1, i.e. the command c_{k−2} of cycle k−2,
// through its current loop's lag. A first-order lag makes τ_actual(k) a
// weighted mean of the commands it was given, c_{k−2}, c_{k−3}, ..., the
// older ones with weights that fall as e^(−nT/T_τ); so
//
//   min(c_{k−2} .. c_{k−9}) − tol  ≤  τ_actual(k)  ≤  max(c_{k−2} .. c_{k−9}) + tol
//
// where tol covers what is left of the commands before those eight
// (with the emulated drives' T_τ = 1 ms: e^(−4) = 1.8 % of a step at the
// elastic cell's 0.5 ms period, where a window of three commands tripped
// on a normal run; e^(−32) at 4 ms) and the per-mille quantisation.
// CellHardware uses tol = 20 per mille of the rated torque 0x6076 (Pagilla:
// 4.9 N·m base, 0.8 N·m elbow): a target altered for one SYNC by more than
// tol beyond what the last eight commands spanned is caught one SYNC after
// the drive applied it.
//
// Only where the drive reports 0x6077 every SYNC: TPDO2 synchronous
// (lockstep pacing, hil/controller/bus_setup.cpp). Cycle-safe.
#pragma once

#include <span>

namespace hil::controller {

/// True if `tau_actual_nm` (SYNC k) lies within `tolerance_nm` of the span
/// of `commands_nm` [N·m]: the commands of cycles k−2 .. k−9 as the
/// drive received them (per mille of 0x6076). Empty: true.
bool torque_actual_plausible(double tau_actual_nm, std::span<const double> commands_nm, double tolerance_nm) noexcept;

}  // namespace hil::controller
