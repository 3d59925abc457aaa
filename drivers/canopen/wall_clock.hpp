// Optional wall-clock driver for programs that run in real time: the
// services take time as a parameter; a real-time program passes
// WallClock::now_us() (steady clock, microseconds since the WallClock was
// created). The plant never uses this; it passes its simulated time.
#pragma once

#include <chrono>
#include <cstdint>

namespace hil::canopen {

class WallClock {
 public:
  WallClock() : start_(std::chrono::steady_clock::now()) {}
  /// Microseconds since construction (monotonic). Never throws; may run in the cycle.
  std::uint64_t now_us() const {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                          std::chrono::steady_clock::now() - start_)
                                          .count());
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace hil::canopen
