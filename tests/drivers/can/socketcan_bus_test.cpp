// Unit tests of the SocketCAN layer that need no kernel CAN: filter mapping,
// error-frame decoding, the error messages, name validation and the bounded
// transmit wait (through its seam). Kernel behaviour is in
// socketcan_vcan_test.cpp (label vcan).
#include "drivers/can/socketcan_bus.hpp"

#include <gtest/gtest.h>

#include <cerrno>
#include <type_traits>

using namespace hil::can;
using namespace std::chrono_literals;

namespace {
// linux/can.h flag bits, spelled out independently of the implementation.
constexpr std::uint32_t kEff = 0x80000000u;
constexpr std::uint32_t kInv = 0x20000000u;

std::array<std::uint8_t, 8> bytes(std::initializer_list<std::uint8_t> b) {
  std::array<std::uint8_t, 8> a{};
  std::copy(b.begin(), b.end(), a.begin());
  return a;
}
}  // namespace

TEST(SocketCanBusType, IsMovableButNotCopyable) {
  static_assert(!std::is_copy_constructible_v<SocketCanBus>);
  static_assert(!std::is_copy_assignable_v<SocketCanBus>);
  static_assert(std::is_nothrow_move_constructible_v<SocketCanBus>);
  static_assert(std::is_nothrow_move_assignable_v<SocketCanBus>);
  SUCCEED();
}

TEST(SocketCanOptions, DefaultsAreAPlainRawSocketWithAllErrorsAnd50msWait) {
  SocketCanOptions o;
  EXPECT_FALSE(o.receive_own_messages);
  EXPECT_TRUE(o.loopback);
  EXPECT_FALSE(o.fd);
  EXPECT_EQ(o.error_mask, 0x1FFFFFFFu);
  EXPECT_EQ(o.transmit_wait, 50ms);
}

TEST(RawFilter, MaskOnlyFilterIgnoresFrameFormat) {
  EXPECT_EQ(to_raw_filter({0x180, 0x780}), (RawCanFilter{0x180, 0x780}));
}

TEST(RawFilter, ExactStandardIdPutsEffFlagInMaskOnly) {
  EXPECT_EQ(to_raw_filter(CanFilter::exact(0x123)), (RawCanFilter{0x123, 0x7FF | kEff}));
}

TEST(RawFilter, ExactExtendedIdPutsEffFlagInIdAndMask) {
  EXPECT_EQ(to_raw_filter(CanFilter::exact(0x1234567, true)),
            (RawCanFilter{0x1234567 | kEff, 0x1FFFFFFF | kEff}));
}

TEST(RawFilter, InvertSetsCanInvFilter) {
  const CanFilter not_sync{0x080, 0x7FF, false, false, true};
  EXPECT_EQ(to_raw_filter(not_sync), (RawCanFilter{0x080 | kInv, 0x7FF}));
}

TEST(RawFilter, FlagBitsInUserIdAndMaskAreDropped) {
  // A caller passing 32-bit junk must not switch on EFF/RTR/INV by accident.
  EXPECT_EQ(to_raw_filter({0xFFFFFFFF, 0xFFFFFFFF}), (RawCanFilter{0x1FFFFFFF, 0x1FFFFFFF}));
}

TEST(ErrorFrame, BusOffIsBusOff) {
  const auto ev = decode_error_frame(0x20000040, {}, 5ns, "vcan0");
  EXPECT_EQ(ev.kind, BusErrorKind::kBusOff);
  EXPECT_EQ(ev.raw_error_class, 0x40u);
  EXPECT_EQ(ev.timestamp, 5ns);
  EXPECT_EQ(ev.description, "vcan0: bus-off");
}

TEST(ErrorFrame, BusOffOutranksControllerState) {
  const auto ev = decode_error_frame(0x44, bytes({0, 0x20}), {});
  EXPECT_EQ(ev.kind, BusErrorKind::kBusOff);
  EXPECT_EQ(ev.description, "bus-off; controller problem: TX error passive");
}

TEST(ErrorFrame, ControllerPassiveAndWarningAreTyped) {
  EXPECT_EQ(decode_error_frame(0x04, bytes({0, 0x10}), {}).kind, BusErrorKind::kErrorPassive);
  EXPECT_EQ(decode_error_frame(0x04, bytes({0, 0x20}), {}).kind, BusErrorKind::kErrorPassive);
  EXPECT_EQ(decode_error_frame(0x04, bytes({0, 0x04}), {}).kind, BusErrorKind::kErrorWarning);
  EXPECT_EQ(decode_error_frame(0x04, bytes({0, 0x08}), {}).kind, BusErrorKind::kErrorWarning);
  // Passive outranks warning when both bits are set.
  EXPECT_EQ(decode_error_frame(0x04, bytes({0, 0x18}), {}).kind, BusErrorKind::kErrorPassive);
}

TEST(ErrorFrame, OtherControllerProblemsKeepTheirDetails) {
  const auto ev = decode_error_frame(0x04, bytes({0, 0x01}), {});
  EXPECT_EQ(ev.kind, BusErrorKind::kControllerProblem);
  EXPECT_EQ(ev.description, "controller problem: RX buffer overflow");
  EXPECT_EQ(decode_error_frame(0x04, bytes({0, 0x40}), {}).description,
            "controller problem: back to error active");
}

TEST(ErrorFrame, ProtocolViolationNamesTypeAndLocation) {
  const auto ev = decode_error_frame(0x08, bytes({0, 0, 0x04, 0x08}), {});
  EXPECT_EQ(ev.kind, BusErrorKind::kProtocolViolation);
  EXPECT_EQ(ev.description, "protocol violation: bit stuffing error at location 0x08");
}

TEST(ErrorFrame, EachRemainingClassHasItsKind) {
  EXPECT_EQ(decode_error_frame(0x20, {}, {}).kind, BusErrorKind::kNoAck);
  EXPECT_EQ(decode_error_frame(0x02, {}, {}).kind, BusErrorKind::kLostArbitration);
  EXPECT_EQ(decode_error_frame(0x10, {}, {}).kind, BusErrorKind::kTransceiverProblem);
  EXPECT_EQ(decode_error_frame(0x100, {}, {}).kind, BusErrorKind::kRestarted);
  EXPECT_EQ(decode_error_frame(0x01, {}, {}).kind, BusErrorKind::kTxTimeout);
  EXPECT_EQ(decode_error_frame(0x80, {}, {}).kind, BusErrorKind::kBusError);
}

TEST(ErrorFrame, DescriptionListsEveryClassAndTheCounters) {
  const auto ev = decode_error_frame(0x2A2, bytes({7, 0, 0, 0, 0, 0, 96, 128}), {});
  EXPECT_EQ(ev.kind, BusErrorKind::kNoAck);  // ACK outranks lost arbitration and bus error
  EXPECT_EQ(ev.description,
            "no ACK on transmission (is any other node on the bus?); lost arbitration at bit 7; "
            "bus error; error counters TX 96, RX 128");
  EXPECT_EQ(ev.raw_data[6], 96);
}

TEST(ErrorFrame, UnknownClassStillGetsADescription) {
  EXPECT_EQ(decode_error_frame(0x400, {}, {}).description, "error frame with class 0x00000400");
}

TEST(SocketCanMessages, TransmitQueueFullSaysWhatToCheck) {
  EXPECT_EQ(socketcan_messages::transmit_queue_full("vcan0", 50ms),
            "transmit queue of vcan0 full for 50 ms: is any node ACKing / is the bus off? check "
            "`ip -details link show vcan0`");
}

TEST(SocketCanMessages, MissingVcanGivesTheCreateCommands) {
  const auto m = socketcan_messages::missing_interface("vcan99");
  EXPECT_NE(m.find("vcan99 does not exist"), std::string::npos) << m;
  EXPECT_NE(m.find("`sudo ip link add dev vcan99 type vcan && sudo ip link set vcan99 up`"),
            std::string::npos) << m;
  EXPECT_NE(m.find("tools/vcan-up vcan99"), std::string::npos) << m;
  EXPECT_NE(m.find("tools/vcan-vm"), std::string::npos) << m;
}

TEST(SocketCanMessages, MissingRealInterfaceGivesTheBitrateCommand) {
  const auto m = socketcan_messages::missing_interface("can0");
  EXPECT_NE(m.find("can0 does not exist"), std::string::npos) << m;
  EXPECT_NE(m.find("`sudo ip link set can0 type can bitrate 1000000 && sudo ip link set can0 up`"),
            std::string::npos) << m;
  EXPECT_EQ(m.find("type vcan"), std::string::npos) << m;
}

TEST(SocketCanMessages, NoKernelSupportPointsToTheVm) {
  const auto m = socketcan_messages::no_socketcan("vcan0");
  EXPECT_NE(m.find("this kernel has no SocketCAN support (CONFIG_CAN"), std::string::npos) << m;
  EXPECT_NE(m.find("run inside tools/vcan-vm"), std::string::npos) << m;
  EXPECT_NE(m.find("vcan0"), std::string::npos) << m;
}

TEST(SocketCanMessages, DownAndNotFdGiveTheFix) {
  EXPECT_EQ(socketcan_messages::interface_down("vcan3"),
            "CAN interface vcan3 is down; bring it up with `sudo ip link set vcan3 up`");
  EXPECT_NE(socketcan_messages::interface_down("can1").find("bitrate 1000000"), std::string::npos);
  const auto m = socketcan_messages::interface_not_fd("vcan0", 16);
  EXPECT_NE(m.find("MTU 16"), std::string::npos) << m;
  EXPECT_NE(m.find("mtu 72"), std::string::npos) << m;
  const auto f = socketcan_messages::fd_not_enabled("vcan0", CanFrame::fd_frame(0x123, std::vector<std::uint8_t>(12, 0)));
  EXPECT_NE(f.find("123##0000000000000000000000000"), std::string::npos) << f;
  EXPECT_NE(f.find("SocketCanOptions::fd"), std::string::npos) << f;
}

TEST(InterfaceName, AcceptsOrdinaryNames) {
  EXPECT_NO_THROW(validate_interface_name("vcan0"));
  EXPECT_NO_THROW(validate_interface_name("can_fd-1.x"));
  EXPECT_NO_THROW(validate_interface_name("abcdefghijklmno"));  // 15 characters
}

TEST(InterfaceName, RejectsEmptyLongAndOddNamesWithTheReason) {
  EXPECT_THROW(validate_interface_name(""), CanBusError);
  try {
    validate_interface_name("abcdefghijklmnop");
    FAIL() << "16-character name accepted";
  } catch (const CanBusError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 15"), std::string::npos) << e.what();
  }
  EXPECT_THROW(validate_interface_name("vcan/0"), CanBusError);
  EXPECT_THROW(validate_interface_name("vcan 0"), CanBusError);
  EXPECT_THROW(validate_interface_name("vcan0:1"), CanBusError);
}

TEST(SocketCanBusOpen, InvalidNameFailsBeforeTouchingTheKernel) {
  try {
    SocketCanBus bus("this-is-too-long-for-linux");
    FAIL() << "opened an impossible interface";
  } catch (const CanBusError& e) {
    EXPECT_NE(std::string(e.what()).find("this-is-too-long-for-linux"), std::string::npos) << e.what();
  }
}

TEST(SocketCanBusOpen, AbsentInterfaceExplainsWhatToDoOnAnyKernel) {
  // Without kernel CAN this reports the missing SocketCAN support, with it the
  // missing interface; either way the message names the interface and the VM.
  try {
    SocketCanBus bus("vcan99");
    FAIL() << "vcan99 exists here; this test assumes it does not";
  } catch (const CanBusError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vcan99"), std::string::npos) << m;
    EXPECT_NE(m.find("tools/vcan-vm"), std::string::npos) << m;
    const bool no_kernel = m.find("no SocketCAN support") != std::string::npos;
    const bool no_iface = m.find("ip link add dev vcan99 type vcan") != std::string::npos;
    EXPECT_TRUE(no_kernel || no_iface) << m;
  }
}

// --- the bounded transmit wait, through its seam ---------------------------

TEST(BoundedTransmitWait, FirstSuccessfulWriteReturnsAtOnce) {
  int writes = 0, waits = 0;
  const int err = send_with_bounded_wait([&] { ++writes; return 0; },
                                         [&](std::chrono::microseconds) { ++waits; }, 50ms, "vcan0");
  EXPECT_EQ(err, 0);
  EXPECT_EQ(writes, 1);
  EXPECT_EQ(waits, 0);
}

TEST(BoundedTransmitWait, RetriesAfterENOBUFSAndEAGAINUntilTheQueueDrains) {
  std::vector<int> results{ENOBUFS, EAGAIN, ENOBUFS, 0};
  std::size_t writes = 0;
  std::vector<std::chrono::microseconds> waits;
  const int err = send_with_bounded_wait([&] { return results[writes++]; },
                                         [&](std::chrono::microseconds t) { waits.push_back(t); },
                                         50ms, "vcan0");
  EXPECT_EQ(err, 0);
  EXPECT_EQ(writes, 4u);
  ASSERT_EQ(waits.size(), 3u);
  for (auto t : waits) {
    EXPECT_GT(t.count(), 0);
    EXPECT_LE(t, std::chrono::microseconds(50ms));  // never waits past the bound
  }
}

TEST(BoundedTransmitWait, StuckQueueThrowsTheClearErrorWithoutSpinning) {
  int writes = 0;
  const auto start = std::chrono::steady_clock::now();
  try {
    send_with_bounded_wait([&] { ++writes; return ENOBUFS; }, [](std::chrono::microseconds) {}, 20ms,
                           "vcan0");
    FAIL() << "a queue that never drains was reported as sent";
  } catch (const CanBusError& e) {
    EXPECT_STREQ(e.what(), socketcan_messages::transmit_queue_full("vcan0", 20ms).c_str());
  }
  // It waited out the whole bound before giving up ...
  EXPECT_GE(std::chrono::steady_clock::now() - start, 20ms);
  // ... sleeping >= 100 us between attempts from the second retry on, even
  // though the fake socket always claims to be writable: a spinning loop
  // would make many thousands of attempts in 20 ms.
  EXPECT_GE(writes, 2);
  EXPECT_LE(writes, 2 + 20000 / 100 + 1);
}

TEST(BoundedTransmitWait, ZeroBoundTriesOnceThenThrows) {
  int writes = 0;
  EXPECT_THROW(send_with_bounded_wait([&] { ++writes; return EAGAIN; }, [](std::chrono::microseconds) {},
                                      0ms, "can0"),
               CanBusError);
  EXPECT_EQ(writes, 1);
}

TEST(BoundedTransmitWait, OtherErrorsAreReturnedImmediately) {
  int writes = 0, waits = 0;
  EXPECT_EQ(send_with_bounded_wait([&] { ++writes; return ENETDOWN; },
                                   [&](std::chrono::microseconds) { ++waits; }, 50ms, "vcan0"),
            ENETDOWN);
  EXPECT_EQ(writes, 1);
  EXPECT_EQ(waits, 0);
}

TEST(BoundedTransmitWait, InterruptedWriteIsRetried) {
  std::vector<int> results{EINTR, 0};
  std::size_t writes = 0;
  EXPECT_EQ(send_with_bounded_wait([&] { return results[writes++]; }, [](std::chrono::microseconds) {},
                                   50ms, "vcan0"),
            0);
  EXPECT_EQ(writes, 2u);
}

TEST(WriteWithBoundedWait, ReportsAStuckQueueAsEnobufsWithoutThrowing) {
  int writes = 0;
  const int err = write_with_bounded_wait([&]() noexcept { ++writes; return EAGAIN; },
                                          [](std::chrono::microseconds) noexcept {}, 5ms);
  EXPECT_EQ(err, ENOBUFS);
  EXPECT_GE(writes, 2);  // retried until the bound
}

TEST(WriteWithBoundedWait, ReturnsOtherErrnosAtOnce) {
  int writes = 0;
  EXPECT_EQ(write_with_bounded_wait([&]() noexcept { ++writes; return ENETDOWN; },
                                    [](std::chrono::microseconds) noexcept {}, 50ms),
            ENETDOWN);
  EXPECT_EQ(writes, 1);
}
