// A CanBus for fuzz targets: every receive() hands out the next frame
// decoded from the fuzzer's bytes (FrameSource), and throws InputExhausted
// once they run out, so a blocking master (SDO client, bring-up waits)
// never sleeps through its timeout. Sent frames are checked: a device or
// master that sends a frame breaking CAN's ID or length rules aborts the
// run (a finding), since every frame on the bus must be decodable.
//
// Frame encoding (5 header bytes, then the payload):
//   b0  bit 0 FD, bit 1 RTR (classic only), bit 2 extended ID, bit 3 BRS
//   b1  CANopen function code in bits 0..3 (COB-ID bits 7..10)
//   b2  node: bit 7 set = the target's node (most frames hit it), else bits 0..6
//   b3  length: classic b3 % 9, FD one of the legal FD lengths (b3 % 16 as DLC)
//   b4  time step: the clock advances by b4 x 100 us before the frame
// The same bytes drive the target's clock (now_us()).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <span>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/can_frame.hpp"
#include "drivers/error/error.hpp"

namespace hil::fuzz {

/// Thrown by FuzzBus::receive() when the input is used up; the target
/// catches it and returns (it is not a std::exception, so no handler of
/// the code under test mistakes it for a bus error).
struct InputExhausted {};

class FrameSource {
 public:
  FrameSource(const std::uint8_t* data, std::size_t size, std::uint8_t target_node)
      : data_(data), size_(size), node_(target_node) {}

  std::optional<can::CanFrame> next() {
    if (size_ - pos_ < 5) return std::nullopt;
    const std::uint8_t* h = data_ + pos_;
    pos_ += 5;
    now_us_ += static_cast<std::uint64_t>(h[4]) * 100u;
    can::CanFrame f;
    f.fd = (h[0] & 0x1) != 0;
    f.rtr = !f.fd && (h[0] & 0x2) != 0;
    f.extended = (h[0] & 0x4) != 0;
    f.bitrate_switch = f.fd && (h[0] & 0x8) != 0;
    const std::uint32_t node = (h[2] & 0x80) ? node_ : (h[2] & 0x7Fu);
    f.id = (static_cast<std::uint32_t>(h[1] & 0x0F) << 7) | node;
    if (f.extended) f.id |= static_cast<std::uint32_t>(h[2]) << 11;
    f.length = f.fd ? static_cast<std::uint8_t>(can::dlc_to_length(h[3] & 0x0F, true))
                    : static_cast<std::uint8_t>(h[3] % 9);
    if (!f.rtr) {
      const std::size_t n = std::min<std::size_t>(f.length, size_ - pos_);
      std::copy_n(data_ + pos_, n, f.data.begin());
      pos_ += n;
    }
    return f;
  }
  std::uint64_t now_us() const { return now_us_; }
  bool empty() const { return size_ - pos_ < 5; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  std::uint8_t node_;
  std::uint64_t now_us_ = 1'000'000;
};

class FuzzBus final : public can::CanBus {
 public:
  explicit FuzzBus(FrameSource& source) : source_(source) {}

  std::error_code try_send(const can::CanFrame& frame) noexcept override {
    if (!frame.is_valid()) std::abort();  // a frame no CAN controller could send
    ++sent_;
    return {};
  }
  std::optional<can::BusEvent> receive(std::chrono::microseconds) override {
    auto f = source_.next();
    if (!f) throw InputExhausted{};
    can::ReceivedFrame rf;
    rf.frame = *f;
    return can::BusEvent{rf};
  }
  void set_filters(std::span<const can::CanFilter>) override {}
  void accept_all() override {}
  std::string name() const override { return "fuzz"; }
  std::uint64_t sent() const { return sent_; }

 private:
  FrameSource& source_;
  std::uint64_t sent_ = 0;
};

/// Runs a blocking setup step (a bring-up reading the fuzz bus): false if
/// the input ran out during it (the target then returns), true if it
/// succeeded or threw the project's error (hil::Error: a refused bring-up,
/// after which the target still runs the cyclic handlers). Any other
/// exception escapes: libFuzzer reports it as a finding.
template <class Setup>
bool run_setup(Setup&& setup) {
  try {
    setup();
  } catch (const InputExhausted&) {
    return false;
  } catch (const hil::Error&) {
  }
  return true;
}

}  // namespace hil::fuzz
