#include "drivers/can/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <thread>
#include <utility>

#include "drivers/can/candump_format.hpp"

namespace hil::can {

static_assert(sizeof(RawCanFilter) == sizeof(struct can_filter));
static_assert(offsetof(RawCanFilter, can_mask) == offsetof(struct can_filter, can_mask));
static_assert(kAllErrorClasses == CAN_ERR_MASK);

namespace {

using std::chrono::duration_cast;
using std::chrono::microseconds;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;
using std::chrono::steady_clock;

std::string errno_text(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }

bool is_vcan_name(const std::string& interface) { return interface.rfind("vcan", 0) == 0; }

std::string bring_up_command(const std::string& interface) {
  if (is_vcan_name(interface)) return "`sudo ip link set " + interface + " up`";
  return "`sudo ip link set " + interface + " type can bitrate 1000000 && sudo ip link set " +
         interface + " up`";
}

std::string hex(std::uint32_t v, int digits = 2) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

timespec to_timespec(microseconds t) {
  if (t.count() < 0) t = microseconds(0);
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.count() / 1000000);
  ts.tv_nsec = static_cast<long>((t.count() % 1000000) * 1000);
  return ts;
}

nanoseconds wall_clock_now() {
  return duration_cast<nanoseconds>(std::chrono::system_clock::now().time_since_epoch());
}

void set_int_option(int fd, int level, int option, int value, const char* what,
                    const std::string& interface) {
  if (::setsockopt(fd, level, option, &value, sizeof value) != 0)
    throw CanBusError("cannot set " + std::string(what) + " = " + std::to_string(value) +
                      " on the CAN socket of " + interface + ": " + errno_text(errno));
}

// One controller-problem byte (data[1]) as text.
std::string controller_details(std::uint8_t d) {
  std::string s;
  auto add = [&](std::uint8_t bit, const char* text) {
    if (d & bit) s += (s.empty() ? "" : ", ") + std::string(text);
  };
  add(CAN_ERR_CRTL_RX_OVERFLOW, "RX buffer overflow");
  add(CAN_ERR_CRTL_TX_OVERFLOW, "TX buffer overflow");
  add(CAN_ERR_CRTL_RX_WARNING, "RX error warning");
  add(CAN_ERR_CRTL_TX_WARNING, "TX error warning");
  add(CAN_ERR_CRTL_RX_PASSIVE, "RX error passive");
  add(CAN_ERR_CRTL_TX_PASSIVE, "TX error passive");
  add(CAN_ERR_CRTL_ACTIVE, "back to error active");
  return s.empty() ? "unspecified" : s;
}

std::string protocol_details(std::uint8_t type, std::uint8_t location) {
  std::string s;
  auto add = [&](std::uint8_t bit, const char* text) {
    if (type & bit) s += (s.empty() ? "" : ", ") + std::string(text);
  };
  add(CAN_ERR_PROT_BIT, "single bit error");
  add(CAN_ERR_PROT_FORM, "frame format error");
  add(CAN_ERR_PROT_STUFF, "bit stuffing error");
  add(CAN_ERR_PROT_BIT0, "unable to send dominant bit");
  add(CAN_ERR_PROT_BIT1, "unable to send recessive bit");
  add(CAN_ERR_PROT_OVERLOAD, "bus overload");
  add(CAN_ERR_PROT_ACTIVE, "active error announcement");
  add(CAN_ERR_PROT_TX, "error on transmission");
  if (s.empty()) s = "unspecified";
  if (location) s += " at location " + hex(location);
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------
// Pure helpers

RawCanFilter to_raw_filter(const CanFilter& f) {
  RawCanFilter r;
  // The mask is applied to the received can_id including its flag bits, so
  // keep ID bits only unless the frame format is to be matched too.
  r.can_id = f.id & CAN_EFF_MASK;
  r.can_mask = f.mask & CAN_EFF_MASK;
  if (f.match_frame_format) {
    r.can_mask |= CAN_EFF_FLAG;
    if (f.extended) r.can_id |= CAN_EFF_FLAG;
  }
  if (f.invert) r.can_id |= CAN_INV_FILTER;
  return r;
}

BusErrorEvent decode_error_frame(std::uint32_t can_id, const std::array<std::uint8_t, 8>& data,
                                 nanoseconds timestamp, const std::string& interface) {
  BusErrorEvent ev;
  ev.raw_error_class = can_id & CAN_ERR_MASK;
  ev.raw_data = data;
  ev.timestamp = timestamp;
  const std::uint32_t c = ev.raw_error_class;

  // Most severe class first.
  const std::uint8_t crtl = data[1];
  if (c & CAN_ERR_BUSOFF) ev.kind = BusErrorKind::kBusOff;
  else if ((c & CAN_ERR_CRTL) && (crtl & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)))
    ev.kind = BusErrorKind::kErrorPassive;
  else if ((c & CAN_ERR_CRTL) && (crtl & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)))
    ev.kind = BusErrorKind::kErrorWarning;
  else if (c & CAN_ERR_CRTL) ev.kind = BusErrorKind::kControllerProblem;
  else if (c & CAN_ERR_RESTARTED) ev.kind = BusErrorKind::kRestarted;
  else if (c & CAN_ERR_ACK) ev.kind = BusErrorKind::kNoAck;
  else if (c & CAN_ERR_LOSTARB) ev.kind = BusErrorKind::kLostArbitration;
  else if (c & CAN_ERR_PROT) ev.kind = BusErrorKind::kProtocolViolation;
  else if (c & CAN_ERR_TRX) ev.kind = BusErrorKind::kTransceiverProblem;
  else if (c & CAN_ERR_TX_TIMEOUT) ev.kind = BusErrorKind::kTxTimeout;
  else ev.kind = BusErrorKind::kBusError;

  std::string d;
  auto add = [&](const std::string& part) { d += (d.empty() ? "" : "; ") + part; };
  if (c & CAN_ERR_BUSOFF) add("bus-off");
  if (c & CAN_ERR_CRTL) add("controller problem: " + controller_details(crtl));
  if (c & CAN_ERR_RESTARTED) add("controller restarted");
  if (c & CAN_ERR_ACK) add("no ACK on transmission (is any other node on the bus?)");
  if (c & CAN_ERR_LOSTARB)
    add(data[0] ? "lost arbitration at bit " + std::to_string(data[0]) : "lost arbitration");
  if (c & CAN_ERR_PROT) add("protocol violation: " + protocol_details(data[2], data[3]));
  if (c & CAN_ERR_TRX) add("transceiver problem " + hex(data[4]));
  if (c & CAN_ERR_TX_TIMEOUT) add("TX timeout");
  if (c & CAN_ERR_BUSERROR) add("bus error");
  if (c & CAN_ERR_CNT)
    add("error counters TX " + std::to_string(data[6]) + ", RX " + std::to_string(data[7]));
  if (d.empty()) d = "error frame with class " + hex(c, 8);
  ev.description = interface.empty() ? d : interface + ": " + d;
  return ev;
}

namespace socketcan_messages {

std::string missing_interface(const std::string& interface) {
  if (is_vcan_name(interface))
    return "CAN interface " + interface + " does not exist; create it with `sudo ip link add dev " +
           interface + " type vcan && sudo ip link set " + interface + " up` (or `sudo tools/vcan-up " +
           interface + "`; where the kernel has no CAN: `tools/vcan-vm --ifaces " + interface +
           " -- COMMAND`)";
  return "CAN interface " + interface +
         " does not exist (is the adapter connected and its driver loaded? see `ip link show`); "
         "then configure and raise it with `sudo ip link set " +
         interface + " type can bitrate 1000000 && sudo ip link set " + interface + " up`";
}

std::string no_socketcan(const std::string& interface) {
  return "cannot open CAN interface " + interface +
         ": this kernel has no SocketCAN support (CONFIG_CAN; socket(PF_CAN, SOCK_RAW, CAN_RAW) "
         "failed); load it with `sudo modprobe can-raw` if it is a module, or run inside "
         "tools/vcan-vm, e.g. `tools/vcan-vm --ifaces " +
         interface + " -- COMMAND`";
}

std::string interface_down(const std::string& interface) {
  return "CAN interface " + interface + " is down; bring it up with " + bring_up_command(interface);
}

std::string transmit_queue_full(const std::string& interface, milliseconds waited) {
  return "transmit queue of " + interface + " full for " + std::to_string(waited.count()) +
         " ms: is any node ACKing / is the bus off? check `ip -details link show " + interface + "`";
}

std::string fd_not_enabled(const std::string& interface, const CanFrame& frame) {
  return "cannot send CAN FD frame " + to_compact(frame) + " on " + interface +
         ": the bus was opened without CAN FD (set SocketCanOptions::fd = true; the interface "
         "needs MTU 72)";
}

std::string interface_not_fd(const std::string& interface, int mtu) {
  std::string fix = is_vcan_name(interface)
                        ? "`sudo ip link set " + interface + " down && sudo ip link set " + interface +
                              " mtu 72 && sudo ip link set " + interface + " up`"
                        : "`sudo ip link set " + interface +
                              " type can bitrate 1000000 dbitrate 5000000 fd on && sudo ip link set " +
                              interface + " up`";
  return "CAN interface " + interface + " has MTU " + std::to_string(mtu) +
         " (classic CAN only) but CAN FD was requested; enable FD with " + fix;
}

}  // namespace socketcan_messages

void validate_interface_name(const std::string& interface) {
  if (interface.empty())
    throw CanBusError("empty CAN interface name (expected e.g. vcan0 or can0)");
  if (interface.size() >= IFNAMSIZ)
    throw CanBusError("CAN interface name '" + interface + "' is " + std::to_string(interface.size()) +
                      " characters long; Linux allows at most " + std::to_string(IFNAMSIZ - 1));
  for (char ch : interface) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '/' || ch == ':' || u <= ' ' || u >= 0x7F)
      throw CanBusError("CAN interface name '" + interface +
                        "' contains an invalid character (use letters, digits, '_', '.', '-')");
  }
}

int send_with_bounded_wait(const std::function<int()>& try_write,
                           const std::function<void(microseconds)>& wait_writable,
                           milliseconds bound, const std::string& interface) {
  int full = 0;  // the last queue-full errno, to tell a timeout from ENOBUFS given back
  const int err = write_with_bounded_wait(
      [&] {
        const int e = try_write();
        full = (e == ENOBUFS || e == EAGAIN) ? e : 0;
        return e;
      },
      wait_writable, bound);
  if (err != 0 && full != 0) throw CanBusError(socketcan_messages::transmit_queue_full(interface, bound),
                                               SendErrc::kQueueFull);
  return err;
}

// ---------------------------------------------------------------------------
// SocketCanBus

SocketCanBus::SocketCanBus(std::string interface, SocketCanOptions options)
    : interface_(std::move(interface)), options_(options) {
  validate_interface_name(interface_);
  if (options_.transmit_wait.count() < 0)
    throw CanBusError("negative transmit_wait (" + std::to_string(options_.transmit_wait.count()) +
                      " ms) for " + interface_);

  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    const int err = errno;
    if (err == EAFNOSUPPORT || err == EPROTONOSUPPORT)
      throw CanBusError(socketcan_messages::no_socketcan(interface_));
    throw CanBusError("cannot create a CAN_RAW socket for " + interface_ + ": " + errno_text(err));
  }
  try {
    ifreq ifr{};
    std::memcpy(ifr.ifr_name, interface_.c_str(), interface_.size() + 1);
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) {
      const int err = errno;
      if (err == ENODEV) throw CanBusError(socketcan_messages::missing_interface(interface_));
      throw CanBusError("cannot look up CAN interface " + interface_ + ": " + errno_text(err));
    }
    const int ifindex = ifr.ifr_ifindex;

    if (::ioctl(fd_, SIOCGIFHWADDR, &ifr) == 0 && ifr.ifr_hwaddr.sa_family != ARPHRD_CAN)
      throw CanBusError("interface " + interface_ + " is not a CAN interface (link type " +
                        std::to_string(ifr.ifr_hwaddr.sa_family) +
                        "); list CAN interfaces with `ip -details link show type can` or `ip link "
                        "show type vcan`");
    if (::ioctl(fd_, SIOCGIFFLAGS, &ifr) != 0)
      throw CanBusError("cannot read the flags of " + interface_ + ": " + errno_text(errno));
    if (!(ifr.ifr_flags & IFF_UP)) throw CanBusError(socketcan_messages::interface_down(interface_));
    if (options_.fd) {
      if (::ioctl(fd_, SIOCGIFMTU, &ifr) != 0)
        throw CanBusError("cannot read the MTU of " + interface_ + ": " + errno_text(errno));
      if (ifr.ifr_mtu != static_cast<int>(CANFD_MTU))
        throw CanBusError(socketcan_messages::interface_not_fd(interface_, ifr.ifr_mtu));
      set_int_option(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1, "CAN_RAW_FD_FRAMES", interface_);
    }
    set_int_option(fd_, SOL_CAN_RAW, CAN_RAW_LOOPBACK, options_.loopback ? 1 : 0, "CAN_RAW_LOOPBACK",
                   interface_);
    set_int_option(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options_.receive_own_messages ? 1 : 0,
                   "CAN_RAW_RECV_OWN_MSGS", interface_);
    const can_err_mask_t err_mask = options_.error_mask & CAN_ERR_MASK;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
      throw CanBusError("cannot set CAN_RAW_ERR_FILTER " + hex(err_mask, 8) + " on " + interface_ +
                        ": " + errno_text(errno));
    const int on = 1;
    if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) != 0)
      set_int_option(fd_, SOL_SOCKET, SO_TIMESTAMP, 1, "SO_TIMESTAMP", interface_);
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);  // optional drop counter
    if (options_.receive_buffer_bytes > 0)
      set_int_option(fd_, SOL_SOCKET, SO_RCVBUF, options_.receive_buffer_bytes, "SO_RCVBUF", interface_);
    if (options_.send_buffer_bytes > 0)
      set_int_option(fd_, SOL_SOCKET, SO_SNDBUF, options_.send_buffer_bytes, "SO_SNDBUF", interface_);

    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      const int err = errno;
      if (err == ENODEV) throw CanBusError(socketcan_messages::missing_interface(interface_));
      throw CanBusError("cannot bind a CAN_RAW socket to " + interface_ + ": " + errno_text(err));
    }
  } catch (...) {  // kept: closes the socket and rethrows (setup path, no send)
    close_socket();
    throw;
  }
}

SocketCanBus::~SocketCanBus() { close_socket(); }

SocketCanBus::SocketCanBus(SocketCanBus&& other) noexcept
    : interface_(std::move(other.interface_)),
      options_(other.options_),
      fd_(std::exchange(other.fd_, -1)),
      dropped_frames_(other.dropped_frames_) {}

SocketCanBus& SocketCanBus::operator=(SocketCanBus&& other) noexcept {
  if (this != &other) {
    close_socket();
    interface_ = std::move(other.interface_);
    options_ = other.options_;
    fd_ = std::exchange(other.fd_, -1);
    dropped_frames_ = other.dropped_frames_;
  }
  return *this;
}

void SocketCanBus::close_socket() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void SocketCanBus::require_open() const {
  if (fd_ < 0) throw CanBusError("SocketCanBus used after it was moved from");
}

std::error_code SocketCanBus::try_send(const CanFrame& frame) noexcept {
  if (!frame.is_valid() || (frame.fd && !options_.fd)) return SendErrc::kInvalidFrame;
  if (fd_ < 0) return SendErrc::kClosed;

  canfd_frame buf{};
  buf.can_id = frame.id | (frame.extended ? CAN_EFF_FLAG : 0u);
  std::size_t size = CAN_MTU;
  if (frame.fd) {
    size = CANFD_MTU;
    buf.len = frame.length;
    buf.flags = static_cast<std::uint8_t>((frame.bitrate_switch ? CANFD_BRS : 0) |
                                          (frame.error_state_indicator ? CANFD_ESI : 0));
  } else {
    if (frame.rtr) buf.can_id |= CAN_RTR_FLAG;
    buf.len = frame.length;  // for RTR: the requested DLC
  }
  if (!frame.rtr) std::memcpy(buf.data, frame.data.data(), frame.length);

  const int fd = fd_;
  auto try_write = [&]() noexcept -> int {
    const ssize_t n = ::write(fd, &buf, size);
    if (n == static_cast<ssize_t>(size)) return 0;
    if (n < 0) return errno;
    return EIO;  // a CAN socket never writes part of a frame
  };
  auto wait_writable = [&](microseconds timeout) noexcept {
    pollfd p{fd, POLLOUT, 0};
    const timespec ts = to_timespec(timeout);
    (void)::ppoll(&p, 1, &ts, nullptr);
  };
  const int err = write_with_bounded_wait(try_write, wait_writable, options_.transmit_wait);
  switch (err) {
    case 0: return {};
    case ENOBUFS:
    case EAGAIN: return SendErrc::kQueueFull;
    case ENETDOWN: return SendErrc::kInterfaceDown;
    case ENODEV:
    case ENXIO: return SendErrc::kInterfaceGone;
    case EINVAL:
      if (frame.fd) return SendErrc::kInvalidFrame;  // the interface's MTU changed under us
      [[fallthrough]];
    default: return {err, std::system_category()};
  }
}

void SocketCanBus::send(const CanFrame& frame) {
  frame.validate();
  if (frame.fd && !options_.fd) throw CanFrameError(socketcan_messages::fd_not_enabled(interface_, frame));
  require_open();
  const std::error_code ec = try_send(frame);
  if (!ec) return;
  if (ec == SendErrc::kQueueFull)
    throw CanBusError(socketcan_messages::transmit_queue_full(interface_, options_.transmit_wait), ec);
  if (ec == SendErrc::kInterfaceDown) throw CanBusError(socketcan_messages::interface_down(interface_), ec);
  if (ec == SendErrc::kInterfaceGone)
    throw CanBusError("CAN interface " + interface_ + " disappeared while sending " + to_compact(frame), ec);
  if (ec == SendErrc::kInvalidFrame)
    throw CanBusError("CAN interface " + interface_ + " rejected FD frame " + to_compact(frame) +
                      " (is its MTU still 72? `ip link show " + interface_ + "`)", ec);
  throw CanBusError("cannot send " + to_compact(frame) + " on " + interface_ + ": " +
                    errno_text(ec.value()), ec);
}

std::optional<BusEvent> SocketCanBus::receive(microseconds timeout) {
  require_open();
  const auto deadline = steady_clock::now() + timeout;
  // Read first, wait only when nothing is queued: a frame already there (the
  // rest of a burst, what a batching reader finds) costs one recvmsg, not a
  // ppoll and a recvmsg (docs/performance.md, "A lockstep cycle").
  for (;;) {
    canfd_frame buf{};
    iovec iov{&buf, sizeof buf};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(timeval)) +
                                  CMSG_SPACE(sizeof(std::uint32_t)) + 64];
    msghdr msg{};
    sockaddr_can from{};
    msg.msg_name = &from;
    msg.msg_namelen = sizeof from;
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const int err = errno;
      if (err == EINTR) continue;
      if (err == EAGAIN) {
        const auto left = duration_cast<microseconds>(deadline - steady_clock::now());
        if (left <= microseconds(0)) return std::nullopt;
        pollfd p{fd_, POLLIN, 0};
        const timespec ts = to_timespec(left);
        const int ready = ::ppoll(&p, 1, &ts, nullptr);
        if (ready < 0 && errno != EINTR)
          throw CanBusError("waiting for frames on " + interface_ + " failed: " + errno_text(errno));
        if (ready > 0 && (p.revents & POLLNVAL)) throw CanBusError("CAN socket of " + interface_ + " is closed");
        if (ready == 0) return std::nullopt;
        continue;
      }
      if (err == EBADF) throw CanBusError("CAN socket of " + interface_ + " is closed");
      if (err == ENETDOWN)
        throw CanBusError("CAN interface " + interface_ + " went down; bring it up with " +
                          bring_up_command(interface_));
      if (err == ENODEV)
        throw CanBusError("CAN interface " + interface_ + " disappeared (was it deleted?); " +
                          socketcan_messages::missing_interface(interface_));
      throw CanBusError("reading from CAN interface " + interface_ + " failed: " + errno_text(err));
    }

    nanoseconds stamp{0};
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec t;
        std::memcpy(&t, CMSG_DATA(c), sizeof t);
        stamp = std::chrono::seconds(t.tv_sec) + nanoseconds(t.tv_nsec);
      } else if (c->cmsg_type == SCM_TIMESTAMP) {
        timeval t;
        std::memcpy(&t, CMSG_DATA(c), sizeof t);
        stamp = std::chrono::seconds(t.tv_sec) + microseconds(t.tv_usec);
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::memcpy(&dropped_frames_, CMSG_DATA(c), sizeof dropped_frames_);
      }
    }
    if (stamp.count() == 0) stamp = wall_clock_now();

    const bool is_fd = n == static_cast<ssize_t>(CANFD_MTU);
    if (!is_fd && n != static_cast<ssize_t>(CAN_MTU))
      throw CanBusError("unexpected " + std::to_string(n) + "-byte read from CAN interface " +
                        interface_ + " (expected " + std::to_string(CAN_MTU) + " or " +
                        std::to_string(CANFD_MTU) + ")");

    if (buf.can_id & CAN_ERR_FLAG) {
      std::array<std::uint8_t, 8> data{};
      std::memcpy(data.data(), buf.data, data.size());
      return decode_error_frame(buf.can_id, data, stamp, interface_);
    }
    CanFrame f;
    f.extended = (buf.can_id & CAN_EFF_FLAG) != 0;
    f.id = buf.can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    if (is_fd) {
      f.fd = true;
      f.bitrate_switch = (buf.flags & CANFD_BRS) != 0;
      f.error_state_indicator = (buf.flags & CANFD_ESI) != 0;
      f.length = static_cast<std::uint8_t>(std::min<std::size_t>(buf.len, kMaxFdLength));
      if (!is_valid_fd_length(f.length)) f.length = static_cast<std::uint8_t>(round_up_fd_length(f.length));
    } else {
      f.rtr = (buf.can_id & CAN_RTR_FLAG) != 0;
      f.length = static_cast<std::uint8_t>(std::min<std::size_t>(buf.len, kMaxClassicLength));
    }
    if (!f.rtr) std::memcpy(f.data.data(), buf.data, f.length);
    return ReceivedFrame{f, stamp};
  }
}

void SocketCanBus::set_filters(std::span<const CanFilter> filters) {
  require_open();
  std::vector<can_filter> raw;
  raw.reserve(filters.size());
  for (const auto& f : filters) {
    const RawCanFilter r = to_raw_filter(f);
    raw.push_back(can_filter{r.can_id, r.can_mask});
  }
  // optlen 0 installs no filter: the socket then receives no frames.
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.empty() ? nullptr : raw.data(),
                   static_cast<socklen_t>(raw.size() * sizeof(can_filter))) != 0)
    throw CanBusError("cannot set " + std::to_string(raw.size()) + " CAN_RAW_FILTER entries on " +
                      interface_ + ": " + errno_text(errno));
}

void SocketCanBus::accept_all() {
  const CanFilter all{};  // id 0, mask 0: every frame
  set_filters(std::span<const CanFilter>(&all, 1));
}

}  // namespace hil::can
