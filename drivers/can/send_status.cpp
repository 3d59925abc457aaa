#include "drivers/can/send_status.hpp"

#include <string>

namespace hil::can {

namespace {

class SendCategory final : public std::error_category {
 public:
  const char* name() const noexcept override { return "can.send"; }
  std::string message(int value) const override {
    switch (static_cast<SendErrc>(value)) {
      case SendErrc::kQueueFull: return "transmit queue full";
      case SendErrc::kInterfaceDown: return "CAN interface down";
      case SendErrc::kInterfaceGone: return "CAN interface disappeared";
      case SendErrc::kInvalidFrame: return "invalid CAN frame for this bus";
      case SendErrc::kClosed: return "CAN bus closed";
    }
    return "unknown send status " + std::to_string(value);
  }
  std::error_condition default_error_condition(int value) const noexcept override {
    switch (static_cast<SendErrc>(value)) {
      case SendErrc::kQueueFull: return std::errc::no_buffer_space;
      case SendErrc::kInterfaceDown: return std::errc::network_down;
      case SendErrc::kInterfaceGone: return std::errc::no_such_device;
      case SendErrc::kInvalidFrame: return std::errc::invalid_argument;
      case SendErrc::kClosed: return std::errc::bad_file_descriptor;
    }
    return {value, *this};
  }
};

}  // namespace

const std::error_category& send_category() noexcept {
  static const SendCategory category;
  return category;
}

std::error_code make_error_code(SendErrc e) noexcept { return {static_cast<int>(e), send_category()}; }

}  // namespace hil::can
