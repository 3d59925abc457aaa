#include "hil/controller/drive_feedback_check.hpp"

#include <cmath>

namespace hil::controller {

FeedbackVerdict DriveFeedbackCheck::check(std::size_t j, std::uint64_t sync_index, double q_rad, double v_rad_s,
                                          double period_s) noexcept {
  FeedbackVerdict verdict;
  if (j >= last_.size()) return verdict;
  Last& last = last_[j];
  const bool consecutive = last.valid && sync_index == last.sync_index + 1 && period_s > 0.0;
  const double max_speed = limits_.max_speed_rad_s[j];
  if (consecutive) {
    const double dq_over_t = (q_rad - last.q_rad) / period_s;
    const double mismatch = std::abs(dq_over_t - v_rad_s);
    if (mismatch > limits_.velocity_mismatch_rad_s) verdict = {FeedbackVerdict::Kind::kVelocityMismatch, mismatch,
                                                                limits_.velocity_mismatch_rad_s};
    else if (max_speed > 0.0 && std::abs(dq_over_t) > max_speed)
      verdict = {FeedbackVerdict::Kind::kOverSpeed, std::abs(dq_over_t), max_speed};
  }
  if (verdict.plausible() && max_speed > 0.0 && std::abs(v_rad_s) > max_speed)
    verdict = {FeedbackVerdict::Kind::kOverSpeed, std::abs(v_rad_s), max_speed};
  last = {true, sync_index, q_rad};
  return verdict;
}

const char* to_string(FeedbackVerdict::Kind kind) noexcept {
  switch (kind) {
    case FeedbackVerdict::Kind::kPlausible: return "plausible";
    case FeedbackVerdict::Kind::kVelocityMismatch: return "velocity against position difference";
    case FeedbackVerdict::Kind::kOverSpeed: return "joint speed limit";
  }
  return "unknown";
}

}  // namespace hil::controller
