// CanBus over Linux SocketCAN: one CAN_RAW socket bound to a named interface
// (a real controller such as `can0`, or a virtual `vcan0`).
//
//   SocketCanBus bus("vcan0");                       // classic CAN, defaults
//   SocketCanBus fd_bus("vcan1", {.fd = true});      // CAN FD (MTU 72)
//   bus.send(CanFrame::classic(0x123, {0xDE, 0xAD}));
//   if (auto ev = bus.receive(4ms)) ...              // frame or BusErrorEvent
//
// Receive waits in ppoll() (never spins) and reads with recvmsg(), taking
// the kernel's receive timestamp (SO_TIMESTAMPNS, else SO_TIMESTAMP).
// Error frames (CAN_ERR_FLAG) come back as typed BusErrorEvents. A full
// transmit queue (ENOBUFS/EAGAIN) is waited out for a bounded time, then
// reported: try_send() returns SendErrc::kQueueFull, send() throws CanBusError. Setup failures (no SocketCAN in the kernel,
// missing or down interface, no FD support) throw CanBusError naming the
// interface and the command that fixes it.
#pragma once

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/can_bus.hpp"

namespace hil::can {

/// All CAN error classes (linux/can/error.h CAN_ERR_MASK).
inline constexpr std::uint32_t kAllErrorClasses = 0x1FFFFFFF;

/// Socket options of a SocketCanBus; the defaults match a plain CAN_RAW
/// socket except that every error class is reported.
struct SocketCanOptions {
  /// CAN_RAW_RECV_OWN_MSGS: receive the frames this socket sent.
  bool receive_own_messages = false;
  /// CAN_RAW_LOOPBACK: other sockets on this host see our frames. Off, a
  /// frame goes only to the wire (on vcan it then reaches no one).
  bool loopback = true;
  /// CAN_RAW_FD_FRAMES: send and receive CAN FD frames. Needs an FD
  /// interface (MTU 72: `ip link set vcan0 mtu 72`); opening throws otherwise.
  bool fd = false;
  /// CAN_RAW_ERR_FILTER: error classes delivered as BusErrorEvent (0: none).
  std::uint32_t error_mask = kAllErrorClasses;
  /// Longest time try_send()/send() wait for room in a full transmit queue
  /// before reporting SendErrc::kQueueFull (send(): CanBusError).
  std::chrono::milliseconds transmit_wait{50};
  /// SO_RCVBUF / SO_SNDBUF in bytes; 0 keeps the kernel default. A small
  /// send buffer makes a stuck bus report kQueueFull sooner.
  int receive_buffer_bytes = 0;
  int send_buffer_bytes = 0;
};

/// struct can_filter of linux/can.h (same layout): can_id and can_mask with
/// the CAN_EFF_FLAG / CAN_RTR_FLAG / CAN_INV_FILTER bits.
struct RawCanFilter {
  std::uint32_t can_id = 0;
  std::uint32_t can_mask = 0;
  friend bool operator==(const RawCanFilter&, const RawCanFilter&) = default;
};

/// Kernel form of a CanFilter: `extended`/`match_frame_format` become
/// CAN_EFF_FLAG in the mask (and in the id for extended), `invert` becomes
/// CAN_INV_FILTER. Pure; may run anywhere.
RawCanFilter to_raw_filter(const CanFilter& filter);

/// Decode a CAN_ERR_FLAG frame (`can_id` with or without the flag bits,
/// `data` its 8 payload bytes) into a typed event. `kind` is the most severe
/// class present (bus-off > error-passive > error-warning > other controller
/// problem > restarted > no ACK > lost arbitration > protocol violation >
/// transceiver > TX timeout > bus error); `description` lists every class
/// with its details, prefixed by `interface` if not empty. Pure; never throws.
BusErrorEvent decode_error_frame(std::uint32_t can_id, const std::array<std::uint8_t, 8>& data,
                                 std::chrono::nanoseconds timestamp,
                                 const std::string& interface = {});

/// The messages SocketCanBus throws, exposed so tests check them without a
/// kernel. Each names the interface and the command that fixes the problem.
namespace socketcan_messages {
/// Interface does not exist: for "vcan*" the `ip link add ... type vcan`
/// command (or tools/vcan-up, tools/vcan-vm); otherwise the bitrate setup.
std::string missing_interface(const std::string& interface);
/// socket(PF_CAN) failed with EAFNOSUPPORT/EPROTONOSUPPORT.
std::string no_socketcan(const std::string& interface);
/// Interface exists but is not up.
std::string interface_down(const std::string& interface);
/// Transmit queue stayed full for `waited`.
std::string transmit_queue_full(const std::string& interface, std::chrono::milliseconds waited);
/// An FD frame sent on a bus opened without SocketCanOptions::fd.
std::string fd_not_enabled(const std::string& interface, const CanFrame& frame);
/// fd requested but the interface's MTU is `mtu` (not 72).
std::string interface_not_fd(const std::string& interface, int mtu);
}  // namespace socketcan_messages

/// Throws CanBusError unless `interface` is a usable Linux interface name
/// (1..15 characters, no '/', ':' ... or whitespace). Kernel-independent.
void validate_interface_name(const std::string& interface);

/// The bounded transmit wait of SocketCanBus::send, separated from the
/// socket so it can be tested with fakes. `try_write` returns 0 when the
/// frame was queued or an errno value; `wait_writable(timeout)` waits up to
/// `timeout` for the socket to become writable (POLLOUT). ENOBUFS and EAGAIN
/// are retried until `bound` has passed (sleeping with growing back-off when
/// the socket reports writable but the queue is still full, never spinning),
/// then CanBusError(transmit_queue_full) is thrown. Any other errno is
/// returned to the caller. Not for the cycle beyond `bound`.
int send_with_bounded_wait(const std::function<int()>& try_write,
                           const std::function<void(std::chrono::microseconds)>& wait_writable,
                           std::chrono::milliseconds bound, const std::string& interface);

/// The same wait without the throw: returns 0, the errno of a failed write,
/// or ENOBUFS when the queue stayed full for `bound`. Never throws if the
/// two callables do not; never allocates (used by SocketCanBus::try_send).
template <class TryWrite, class WaitWritable>
int write_with_bounded_wait(TryWrite&& try_write, WaitWritable&& wait_writable,
                            std::chrono::milliseconds bound) noexcept;

/// Threads: one thread may send() while another receive()s (each is one
/// syscall on the socket); set_filters/accept_all and moves must not race
/// with either.
class SocketCanBus final : public CanBus {
 public:
  /// Open a CAN_RAW socket on `interface` with `options` and receive every
  /// frame (accept_all). Throws CanBusError when the name is invalid, the
  /// kernel has no SocketCAN, the interface is missing, not CAN, or down, or
  /// fd is asked for on a classic-only interface. Not for the cycle.
  explicit SocketCanBus(std::string interface, SocketCanOptions options = {});
  ~SocketCanBus() override;

  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;
  SocketCanBus(SocketCanBus&& other) noexcept;
  SocketCanBus& operator=(SocketCanBus&& other) noexcept;

  /// write() one frame (CAN_MTU or CANFD_MTU). Returns {} when queued;
  /// SendErrc::kInvalidFrame for an invalid frame or an FD frame without
  /// options.fd; kQueueFull when the transmit queue stays full for
  /// options.transmit_wait; kInterfaceDown (ENETDOWN), kInterfaceGone
  /// (ENODEV/ENXIO), kClosed after a move; any other errno in
  /// std::system_category(). Never throws, never allocates. Cycle-safe:
  /// blocks at most transmit_wait.
  std::error_code try_send(const CanFrame& frame) noexcept override;

  /// try_send() for setup paths: throws CanFrameError for an invalid frame
  /// or an FD frame without options.fd, CanBusError (code() = the status,
  /// message naming the interface and the fix) for the rest. Not for the cycle.
  void send(const CanFrame& frame) override;

  /// Wait up to `timeout` (ppoll, microsecond resolution; 0 = poll) for one
  /// frame or error event. Timestamp is the kernel's receive time
  /// (CLOCK_REALTIME ns). Throws CanBusError if the interface went down or
  /// disappeared. Cycle-safe.
  std::optional<BusEvent> receive(std::chrono::microseconds timeout) override;

  /// CAN_RAW_FILTER with these filters (OR-ed); empty: receive no frames
  /// (error events still arrive per options.error_mask). Throws CanBusError
  /// on a socket error. Not for the cycle.
  void set_filters(std::span<const CanFilter> filters) override;
  /// Receive every frame again (one 0:0 filter).
  void accept_all() override;

  /// The interface name, e.g. "vcan0".
  std::string name() const override { return interface_; }

  const SocketCanOptions& options() const { return options_; }
  /// The socket file descriptor (for epoll integration); -1 after a move.
  int native_handle() const { return fd_; }
  /// Frames the kernel dropped because our receive queue was full
  /// (SO_RXQ_OVFL), as of the last receive().
  std::uint32_t dropped_frames() const { return dropped_frames_; }

 private:
  void require_open() const;
  void close_socket() noexcept;

  std::string interface_;
  SocketCanOptions options_;
  int fd_ = -1;
  std::uint32_t dropped_frames_ = 0;
};

template <class TryWrite, class WaitWritable>
int write_with_bounded_wait(TryWrite&& try_write, WaitWritable&& wait_writable,
                            std::chrono::milliseconds bound) noexcept {
  using std::chrono::duration_cast;
  using std::chrono::microseconds;
  using std::chrono::steady_clock;
  constexpr microseconds kFirstBackoff{100};
  constexpr microseconds kMaxBackoff{2000};
  const auto deadline = steady_clock::now() + bound;
  microseconds backoff = kFirstBackoff;
  bool retried = false;
  for (;;) {
    const int err = try_write();
    if (err == 0) return 0;
    if (err == EINTR) continue;
    if (err != ENOBUFS && err != EAGAIN) return err;
    auto now = steady_clock::now();
    if (now >= deadline) return ENOBUFS;
    // Room in the socket buffer (EAGAIN) is signalled by POLLOUT. A full
    // device queue (ENOBUFS) is not: the socket stays writable, so from the
    // second retry on also sleep, doubling up to 2 ms, to never spin.
    wait_writable(duration_cast<microseconds>(deadline - now));
    if (retried) {
      now = steady_clock::now();
      if (now >= deadline) continue;  // one last attempt, then ENOBUFS above
      std::this_thread::sleep_for(std::min(backoff, duration_cast<microseconds>(deadline - now)));
      backoff = std::min(backoff * 2, kMaxBackoff);
    }
    retried = true;
  }
}

}  // namespace hil::can
