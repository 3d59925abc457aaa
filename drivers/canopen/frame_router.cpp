#include "drivers/canopen/frame_router.hpp"

namespace hil::canopen {

void FrameRouter::add(Handler handler, bool exclusive) {
  handlers_.push_back({std::move(handler), exclusive});
}

bool FrameRouter::dispatch(const can::CanFrame& frame, std::uint64_t now_us) const {
  bool consumed = false;
  for (const Entry& e : handlers_) {
    if (e.handler(frame, now_us)) {
      consumed = true;
      if (e.exclusive) break;
    }
  }
  return consumed;
}

}  // namespace hil::canopen
