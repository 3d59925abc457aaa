// SDO client (master side, CiA 301, 7.2.4): blocking upload/download to one
// node's server with a timeout. Expedited and segmented transfers in both
// directions. Failures throw SdoAbort{node, index, subindex, code}: the
// server's abort code, 0x05040000 on timeout, 0x05040001 / 0x05030000 /
// 0x06070010 for malformed, out-of-sequence or wrongly sized replies.
//
// Setup path only (it blocks and throws). Frames that arrive while it waits
// and are not its replies are passed to an optional sink, so a shared
// receive loop (heartbeats, EMCY, other nodes) loses nothing.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/sdo_abort.hpp"

namespace hil::canopen {

class SdoClient {
 public:
  using FrameSink = std::function<void(const can::ReceivedFrame&)>;

  /// Throws CanopenError on an invalid node ID or a non-positive timeout.
  SdoClient(can::CanBus& bus, NodeId server_node,
            std::chrono::milliseconds timeout = std::chrono::milliseconds(500),
            FrameSink other_frames = {});

  /// Reads an object's bytes (expedited or segmented, as the server chooses).
  /// Throws SdoAbort; CanBusError if the bus fails.
  std::vector<std::uint8_t> upload(std::uint16_t index, std::uint8_t subindex);
  /// Writes bytes (expedited for <= 4 bytes, else segmented). Throws SdoAbort.
  void download(std::uint16_t index, std::uint8_t subindex, std::span<const std::uint8_t> data);

  /// Typed read: the reply must have exactly sizeof(T) bytes, else throws
  /// SdoAbort with 0x06070010 (length mismatch).
  template <class T>
  T read(std::uint16_t index, std::uint8_t subindex) {
    static_assert(std::is_arithmetic_v<T>);
    const std::vector<std::uint8_t> b = upload(index, subindex);
    if (b.size() != sizeof(T)) throw_length(index, subindex, b.size(), sizeof(T));
    return get_le<T>(b.data());
  }
  /// Typed write of sizeof(T) little-endian bytes.
  template <class T>
  void write(std::uint16_t index, std::uint8_t subindex, T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::uint8_t b[sizeof(T)];
    put_le<T>(b, value);
    download(index, subindex, {b, sizeof(T)});
  }
  /// VISIBLE_STRING read (e.g. 0x1008 device name).
  std::string read_string(std::uint16_t index, std::uint8_t subindex);
  void write_string(std::uint16_t index, std::uint8_t subindex, const std::string& value);

  NodeId node() const { return node_; }
  void set_timeout(std::chrono::milliseconds timeout);
  std::chrono::milliseconds timeout() const { return timeout_; }
  void set_frame_sink(FrameSink sink) { sink_ = std::move(sink); }

 private:
  [[noreturn]] void throw_length(std::uint16_t index, std::uint8_t sub, std::size_t got,
                                 std::size_t want) const;
  /// Sends a request, waits for the reply frame on 0x580+id.
  can::CanFrame transact(const std::uint8_t (&request)[8], std::uint16_t index,
                         std::uint8_t sub, const char* what);
  void send_abort(std::uint16_t index, std::uint8_t sub, SdoAbortCode code) noexcept;

  can::CanBus& bus_;
  NodeId node_;
  std::chrono::milliseconds timeout_;
  FrameSink sink_;
};

}  // namespace hil::canopen
