// Master side: one receive loop feeding several services. Each handler is a
// `bool(const CanFrame&, uint64_t now_us)` (the handle() methods of the
// services); dispatch() offers the frame to every handler in order and
// returns whether one consumed it.
//
//   FrameRouter router;
//   router.add([&](auto& f, auto t) { return heartbeats.handle(f, t); });
//   router.add([&](auto& f, auto t) { return emcys.handle(f, t); });
//   while (auto rf = bus.receive_frame(1ms)) router.dispatch(rf->frame, now_us());
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "drivers/can/can_frame.hpp"

namespace hil::canopen {

class FrameRouter {
 public:
  using Handler = std::function<bool(const can::CanFrame&, std::uint64_t now_us)>;

  /// Adds a handler. `exclusive`: stop offering the frame to later handlers
  /// once this one consumed it. Setup path.
  void add(Handler handler, bool exclusive = false);
  /// Offers `frame` to the handlers; true if at least one consumed it.
  /// Never throws if the handlers do not; may run in the cycle.
  bool dispatch(const can::CanFrame& frame, std::uint64_t now_us) const;
  std::size_t size() const { return handlers_.size(); }

 private:
  struct Entry {
    Handler handler;
    bool exclusive;
  };
  std::vector<Entry> handlers_;
};

}  // namespace hil::canopen
