// Controller-side plausibility of each drive's TPDO1 (position actual
// 0x6064, velocity actual 0x606C), checked in every cycle before the law
// sees the values. A node that sends wrong data (its firmware, a gateway)
// passes the CAN CRC; a controller that believes it commands the arm on a
// fiction (docs/safety.md, "Corrupted PDOs": a flipped bit in a velocity
// made the law command full torque and the tool hit the workpiece at up to
// 22 m/s). This check stops the cell instead.
//
// For drive j, with the samples (q_{k−1}) and (q_k, v_k) of two consecutive
// SYNCs and T the SYNC period (0x1006):
//
//   velocity mismatch   |(q_k − q_{k−1}) / T − v_k|  >  velocity_mismatch_rad_s
//   over speed          |v_k| > max_speed_rad_s  or  |q_k − q_{k−1}| > max_speed_rad_s · T
//                       (only when max_speed_rad_s > 0)
//
// Why v_k against the position difference: a CiA 402 drive reports 0x606C
// as its encoder's count difference over the period (the emulated drive
// exactly so: plant/drive_physics.hpp, v = (counts_k − counts_{k−1}) / T),
// or that difference filtered. Physics cannot make the two disagree by
// more than the filter's lag (acceleration × its time constant), so a
// flipped bit in either field shows as a mismatch in the cycle it arrives:
// a position step of n counts as n / T counts/s, a velocity bit as its own
// weight. Samples of non-consecutive SYNCs (a late or lost TPDO1) are not
// compared: the check starts again from the next sample.
//
// Plain data, no allocation, no clock: cycle-safe (every method noexcept).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "control/cell_law.hpp"

namespace hil::controller {

struct DriveFeedbackLimits {
  /// Largest |Δq/T − v| accepted [rad/s] (motor side, the bus's units).
  /// 1.0 rad/s: 0 in every normal run of the emulated drive (it reports the
  /// count difference itself; measured, docs/safety.md), and it covers a
  /// real drive's 1 ms velocity filter up to 1000 rad/s² (the Pagilla elbow
  /// accelerates at most 40 N·m / 0.12 kg·m² = 333 rad/s²). It catches a
  /// position step of 5 mrad (128 counts of 156 400) or more and a velocity
  /// error of 1 rad/s or more; smaller ones move the law's torque by less
  /// than F_v · 1 rad/s = 10 N·m.
  double velocity_mismatch_rad_s = 1.0;
  /// The drive's top speed [rad/s, motor side]; 0: not checked. One value
  /// per joint.
  std::array<double, hil::control::kMaxJoints> max_speed_rad_s{};
};

/// What a check found (plain data, for HardwareFault).
struct FeedbackVerdict {
  enum class Kind : std::uint8_t {
    kPlausible = 0,
    kVelocityMismatch,  ///< value: |Δq/T − v| [rad/s], limit: velocity_mismatch_rad_s
    kOverSpeed,         ///< value: the larger of |v| and |Δq|/T [rad/s], limit: max_speed_rad_s
  };
  Kind kind = Kind::kPlausible;
  double value = 0.0;
  double limit = 0.0;
  bool plausible() const noexcept { return kind == Kind::kPlausible; }
};

class DriveFeedbackCheck {
 public:
  explicit DriveFeedbackCheck(const DriveFeedbackLimits& limits = {}) noexcept : limits_(limits) {}

  /// Checks joint j's sample of SYNC `sync_index` (q [rad], v [rad/s], motor
  /// side) against its sample of SYNC sync_index − 1, if that one was
  /// checked, with the SYNC period `period_s` (> 0); then keeps it for the
  /// next. The first sample, and one after a gap, is only kept (plausible).
  FeedbackVerdict check(std::size_t j, std::uint64_t sync_index, double q_rad, double v_rad_s,
                        double period_s) noexcept;
  /// Forgets every joint's last sample (e.g. after bring-up).
  void reset() noexcept { last_ = {}; }
  const DriveFeedbackLimits& limits() const noexcept { return limits_; }

 private:
  struct Last {
    bool valid = false;
    std::uint64_t sync_index = 0;
    double q_rad = 0.0;
  };
  DriveFeedbackLimits limits_;
  std::array<Last, hil::control::kMaxJoints> last_{};
};

const char* to_string(FeedbackVerdict::Kind kind) noexcept;

}  // namespace hil::controller
