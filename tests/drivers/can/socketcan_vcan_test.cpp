// Integration tests of SocketCanBus against kernel SocketCAN and can-utils
// (CTest label `vcan`; run them where the kernel has vcan, e.g.
// `tools/vcan-vm --ifaces vcan0,vcan1 -- build/bin/can_vcan_tests`).
//
// As root (the VM) every test works on its own scratch vcan interface that
// it creates and deletes, so tests running in parallel never see each
// other's frames; as a normal user they fall back to the existing vcan0
// (classic tests) and vcan1 (FD tests, MTU 72) and skip what needs root.
//
// No test depends on timing: "nothing arrived" is proven by a later frame
// arriving first (the kernel delivers in order), and candump is synchronised
// with marker frames before the frames under test are sent.
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <thread>

#include "drivers/can/bus_factory.hpp"
#include "drivers/can/candump_format.hpp"
#include "drivers/can/socketcan_bus.hpp"
#include "drivers/process/child_process.hpp"

namespace hil::can {
// gtest prints frames in candump form.
inline void PrintTo(const CanFrame& f, std::ostream* os) { *os << to_compact(f); }
}  // namespace hil::can

using namespace hil::can;
using namespace std::chrono_literals;
using hil::process::ChildProcess;

namespace {

// Runs a program found in PATH to completion (20 s bound); {exit status,
// stdout and stderr together}; {127, why} when it cannot be started.
std::pair<int, std::string> run(std::vector<std::string> argv) {
  try {
    auto r = hil::process::run(std::move(argv));
    return {r.status, r.output};
  } catch (const std::runtime_error& e) {
    return {127, e.what()};
  }
}

// A program found in PATH with stdout and stderr on one pipe.
hil::process::ChildOptions piped_from_path() {
  hil::process::ChildOptions o;
  o.search_path = true;
  return o;
}

constexpr auto kReceiveTimeout = 10s;  // generous: the VM is slow

bool is_root() { return ::geteuid() == 0; }

int read_mtu(const std::string& iface) {
  std::ifstream in("/sys/class/net/" + iface + "/mtu");
  int mtu = -1;
  in >> mtu;
  return mtu;
}

// A vcan interface for one test: created (and deleted) when root, else an
// existing one. `mtu` 16 = classic only, 72 = CAN FD.
class TestInterface {
 public:
  explicit TestInterface(int mtu = 16) {
    static std::atomic<int> counter{0};
    if (!is_root()) {
      name_ = mtu == 72 ? "vcan1" : "vcan0";
      return;
    }
    name_ = "vcant" + std::to_string(::getpid() % 100000) + "x" + std::to_string(counter++);
    const auto [rc, out] =
        run({"ip", "link", "add", "dev", name_, "mtu", std::to_string(mtu), "type", "vcan"});
    if (rc != 0) {
      error_ = "cannot create " + name_ + ": " + out;
      return;
    }
    created_ = true;
    const auto [rc2, out2] = run({"ip", "link", "set", "dev", name_, "up"});
    if (rc2 != 0) error_ = "cannot raise " + name_ + ": " + out2;
  }
  ~TestInterface() {
    if (created_) run({"ip", "link", "del", "dev", name_});
  }
  TestInterface(const TestInterface&) = delete;
  TestInterface& operator=(const TestInterface&) = delete;

  const std::string& name() const { return name_; }
  /// Empty when usable; else why not (the caller fails or skips).
  std::string problem(int mtu) const {
    if (!error_.empty()) return error_;
    const int have = read_mtu(name_);
    if (have < 0)
      return name_ + " does not exist (run as root, or create it: `sudo tools/vcan-up " + name_ + "`)";
    if (mtu == 72 && have != 72)
      return name_ + " has MTU " + std::to_string(have) + ", FD tests need 72";
    return {};
  }
  bool created() const { return created_; }

 private:
  std::string name_;
  std::string error_;
  bool created_ = false;
};

#define REQUIRE_INTERFACE(iface, mtu)                               \
  do {                                                              \
    const std::string why_ = (iface).problem(mtu);                  \
    ASSERT_TRUE(why_.empty()) << why_;                              \
  } while (0)

#define REQUIRE_ROOT()                                                          \
  do {                                                                          \
    if (!is_root()) GTEST_SKIP() << "needs root (runs as root in tools/vcan-vm)"; \
  } while (0)

std::vector<std::uint8_t> pattern(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(seed * 17 + i * 29 + 3);
  return v;
}

// Marker frames for candump synchronisation; no test frame uses these IDs.
const CanFrame kStartMarker = CanFrame::classic(0x1FFFFFF0, {0x5A}, true);
const CanFrame kEndMarker = CanFrame::classic(0x1FFFFFF1, {0xE0}, true);

// candump 2020.11 prints canfd_frame.flags as is, and newer kernels set
// CANFD_FDF (0x04) in every FD frame (`123##5...`); parse_compact accepts it.

// `candump -L IFACE` as a child; lines parsed with parse_any_line.
class Candump {
 public:
  explicit Candump(const std::string& iface)
      : iface_(iface), child_("candump", {"candump", "-L", "-T", "60000", iface}, piped_from_path()) {}

  /// Send start markers through `bus` until candump prints one, so candump
  /// is surely listening. False (with `error` set) if it never does.
  bool sync(CanBus& bus, std::string& error) {
    for (int attempt = 0; attempt < 400; ++attempt) {
      bus.send(kStartMarker);
      while (auto line = child_.read_line(50ms)) {
        auto entry = parse(*line, error);
        if (!entry) return false;
        if (entry->frame == kStartMarker) return true;
      }
      if (child_.at_eof()) {
        error = "candump exited early: " + child_.read_all(1s);
        return false;
      }
    }
    error = "candump printed no marker within 20 s";
    return false;
  }

  /// Send the end marker and return every frame candump printed before it
  /// (start markers left out).
  std::vector<LogEntry> collect(CanBus& bus, std::string& error) {
    bus.send(kEndMarker);
    std::vector<LogEntry> got;
    for (;;) {
      auto line = child_.read_line(kReceiveTimeout);
      if (!line) {
        error = "candump output ended before the end marker";
        return got;
      }
      auto entry = parse(*line, error);
      if (!entry) return got;
      if (entry->frame == kEndMarker) return got;
      if (entry->frame == kStartMarker) continue;
      got.push_back(*entry);
    }
  }

 private:
  std::optional<LogEntry> parse(const std::string& line, std::string& error) {
    try {
      auto entry = parse_any_line(line);
      if (!entry) {
        error = "candump printed a non-frame line: " + line;
        return std::nullopt;
      }
      if (entry->interface != iface_) {
        error = "candump line for another interface: " + line;
        return std::nullopt;
      }
      return entry;
    } catch (const CandumpParseError& e) {
      error = std::string("cannot parse candump output: ") + e.what();
      return std::nullopt;
    }
  }

  std::string iface_;
  ChildProcess child_;
};

// Receive frames until `sentinel` arrives; error events are failures.
std::vector<CanFrame> frames_until(CanBus& bus, const CanFrame& sentinel) {
  std::vector<CanFrame> got;
  for (;;) {
    auto ev = bus.receive(kReceiveTimeout);
    if (!ev) {
      ADD_FAILURE() << "timed out waiting for sentinel " << to_compact(sentinel) << " on " << bus.name();
      return got;
    }
    if (auto* e = std::get_if<BusErrorEvent>(&*ev)) {
      ADD_FAILURE() << "unexpected error event: " << e->description;
      continue;
    }
    const auto& f = std::get<ReceivedFrame>(*ev).frame;
    if (f == sentinel) return got;
    got.push_back(f);
  }
}

std::string compact_list(const std::vector<CanFrame>& frames) {
  std::string s;
  for (const auto& f : frames) s += to_compact(f) + " ";
  return s;
}

void cansend(const std::string& iface, const std::string& frame) {
  const auto [rc, out] = run({"cansend", iface, frame});
  ASSERT_EQ(rc, 0) << "cansend " << iface << " " << frame << ": " << out;
}

}  // namespace

// --- the project -> can-utils -----------------------------------------------

TEST(SocketCanVcan, CandumpSeesSentClassicFramesWithExactIdLengthAndData) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus bus(iface.name());
  Candump dump(iface.name());
  std::string error;
  ASSERT_TRUE(dump.sync(bus, error)) << error;

  std::vector<CanFrame> sent;
  const std::uint32_t std_ids[] = {0x000, 0x123, 0x7FF};
  const std::uint32_t ext_ids[] = {0x00000000, 0x00000123, 0x12345678, 0x1FFFFFFE};
  for (std::size_t len = 0; len <= 8; ++len) {
    sent.push_back(CanFrame::classic(std_ids[len % 3], pattern(len, static_cast<std::uint8_t>(len))));
    sent.push_back(CanFrame::classic(ext_ids[len % 4], pattern(len, static_cast<std::uint8_t>(len + 40)), true));
  }
  CanFrame rtr = CanFrame::classic(0x321, {});
  rtr.rtr = true;
  rtr.length = 3;  // requested DLC
  sent.push_back(rtr);
  for (const auto& f : sent) bus.send(f);

  const auto got = dump.collect(bus, error);
  ASSERT_TRUE(error.empty()) << error;
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    EXPECT_EQ(got[i].frame, sent[i]) << "frame " << i << ": sent " << to_compact(sent[i]) << ", candump "
                                     << to_compact(got[i].frame);
    EXPECT_EQ(got[i].frame.extended, sent[i].extended) << i;
    EXPECT_EQ(got[i].frame.length, sent[i].length) << i;
  }
}

TEST(SocketCanVcan, CandumpSeesSentFdFramesIncluding64Bytes) {
  TestInterface iface(72);
  REQUIRE_INTERFACE(iface, 72);
  SocketCanBus bus(iface.name(), {.fd = true});
  Candump dump(iface.name());
  std::string error;
  ASSERT_TRUE(dump.sync(bus, error)) << error;

  const std::vector<CanFrame> sent = {
      CanFrame::fd_frame(0x123, pattern(64, 1)),
      CanFrame::fd_frame(0x456, pattern(64, 2), false, /*bitrate_switch=*/true),
      CanFrame::fd_frame(0x1ABCDEF0, pattern(64, 3), true, true),
      CanFrame::fd_frame(0x7FF, pattern(12, 4)),
      CanFrame::fd_frame(0x001, pattern(48, 5)),
      CanFrame::fd_frame(0x002, pattern(0, 6)),
      CanFrame::classic(0x003, pattern(8, 7)),  // classic frames still work on an FD bus
  };
  for (const auto& f : sent) bus.send(f);
  const auto got = dump.collect(bus, error);
  ASSERT_TRUE(error.empty()) << error;
  ASSERT_EQ(got.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i)
    EXPECT_EQ(got[i].frame, sent[i]) << "sent " << to_compact(sent[i]) << ", candump "
                                     << to_compact(got[i].frame);
}

// --- can-utils -> the project -------------------------------------------------

TEST(SocketCanVcan, CansendFramesArriveThroughTheBus) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus bus(iface.name());
  // Each cansend argument with the frame written out by hand.
  CanFrame rtr3 = CanFrame::classic(0x123, {}, true);
  rtr3.rtr = true;
  rtr3.length = 3;
  CanFrame rtr0 = CanFrame::classic(0x7FF, {});
  rtr0.rtr = true;
  const std::vector<std::pair<std::string, CanFrame>> cases = {
      {"123#DEADBEEF", CanFrame::classic(0x123, {0xDE, 0xAD, 0xBE, 0xEF})},
      {"5A1#11.2233.44556677.88", CanFrame::classic(0x5A1, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88})},
      {"5AA#", CanFrame::classic(0x5AA, {})},
      {"1F334455#1122334455667788",
       CanFrame::classic(0x1F334455, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}, true)},
      {"00000001#01", CanFrame::classic(0x1, {0x01}, true)},
      {"00000123#R3", rtr3},
      {"7FF#R", rtr0},
  };
  for (const auto& [text, expected] : cases) {
    cansend(iface.name(), text);
    const auto got = bus.receive_frame(kReceiveTimeout);
    ASSERT_TRUE(got.has_value()) << "cansend " << text << " did not arrive";
    EXPECT_EQ(got->frame, expected) << "cansend " << text << " arrived as " << to_compact(got->frame);
    EXPECT_EQ(got->frame.extended, expected.extended) << text;
    EXPECT_EQ(got->frame.rtr, expected.rtr) << text;
  }
}

TEST(SocketCanVcan, CansendFdFramesArriveWithFlags) {
  TestInterface iface(72);
  REQUIRE_INTERFACE(iface, 72);
  SocketCanBus bus(iface.name(), {.fd = true});
  CanFrame brs_esi = CanFrame::fd_frame(0x213, std::vector<std::uint8_t>{0x11, 0x22, 0x33, 0x44}, false, true);
  brs_esi.error_state_indicator = true;
  std::string hex64;
  for (int i = 0; i < 64; ++i) hex64 += "0123456789ABCDEF"[i % 16], hex64 += "0123456789ABCDEF"[(i * 7) % 16];
  std::vector<std::uint8_t> bytes64;
  for (int i = 0; i < 64; ++i) bytes64.push_back(static_cast<std::uint8_t>((i % 16) << 4 | ((i * 7) % 16)));
  const std::vector<std::pair<std::string, CanFrame>> cases = {
      {"213##311223344", brs_esi},
      {"123##0" + hex64, CanFrame::fd_frame(0x123, bytes64)},
      {"1F334455##1" + hex64, CanFrame::fd_frame(0x1F334455, bytes64, true, true)},
      {"124#0102", CanFrame::classic(0x124, {1, 2})},
  };
  for (const auto& [text, expected] : cases) {
    cansend(iface.name(), text);
    const auto got = bus.receive_frame(kReceiveTimeout);
    ASSERT_TRUE(got.has_value()) << "cansend " << text << " did not arrive";
    EXPECT_EQ(got->frame, expected) << "cansend " << text << " arrived as " << to_compact(got->frame);
  }
}

// --- filters --------------------------------------------------------------------

TEST(SocketCanVcan, ReceiveFilterPassesOnlyMatchingFrames) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus tx(iface.name()), rx(iface.name());
  const CanFilter filters[] = {
      {0x180, 0x780},                       // 0x180..0x1FF, either ID format
      CanFilter::exact(0x000),              // NMT, standard only
      CanFilter::exact(0x1ABCDE, true),     // one extended ID
  };
  rx.set_filters(filters);
  const std::vector<CanFrame> sent = {
      CanFrame::classic(0x000, {1}),       CanFrame::classic(0x080, {2}),
      CanFrame::classic(0x181, {3}),       CanFrame::classic(0x1FF, {4}),
      CanFrame::classic(0x201, {5}),       CanFrame::classic(0x181, {6}, true),
      CanFrame::classic(0x1ABCDE, {7}, true), CanFrame::classic(0x4DE, {8}),  // 0x1ABCDE & 0x7FF
      CanFrame::classic(0x000, {9}, true), CanFrame::classic(0x1ABCDF, {10}, true),
  };
  const CanFrame sentinel = CanFrame::classic(0x000, {0xFF});
  for (const auto& f : sent) tx.send(f);
  tx.send(sentinel);
  const auto got = frames_until(rx, sentinel);
  // Worked out by hand from the filters above.
  const std::vector<CanFrame> expected = {sent[0], sent[2], sent[3], sent[5], sent[6]};
  EXPECT_EQ(got, expected) << "got " << compact_list(got);
  // The kernel agrees with CanFilter::matches (which LoopbackBus uses).
  std::vector<CanFrame> modelled;
  for (const auto& f : sent)
    if (std::any_of(std::begin(filters), std::end(filters), [&](const CanFilter& flt) { return flt.matches(f); }))
      modelled.push_back(f);
  EXPECT_EQ(got, modelled);
}

TEST(SocketCanVcan, InvertedFilterPassesEverythingElse) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus tx(iface.name()), rx(iface.name());
  CanFilter not_sync = CanFilter::exact(0x080);
  not_sync.invert = true;
  rx.set_filters(std::span<const CanFilter>(&not_sync, 1));
  const std::vector<CanFrame> sent = {CanFrame::classic(0x080, {}), CanFrame::classic(0x081, {}),
                                      CanFrame::classic(0x080, {}, true), CanFrame::classic(0x080, {1})};
  const CanFrame sentinel = CanFrame::classic(0x7EE, {0xFF});
  for (const auto& f : sent) tx.send(f);
  tx.send(sentinel);
  const auto got = frames_until(rx, sentinel);
  EXPECT_EQ(got, (std::vector<CanFrame>{sent[1], sent[2]})) << "got " << compact_list(got);
}

TEST(SocketCanVcan, EmptyFilterListReceivesNoFramesButStillErrors) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus tx(iface.name()), rx(iface.name()), witness(iface.name());
  rx.set_filters({});
  const CanFrame sentinel = CanFrame::classic(0x7EE, {0xFF});
  tx.send(CanFrame::classic(0x123, {1}));
  tx.send(CanFrame::classic(0x1234567, {2}, true));
  tx.send(sentinel);
  // Once the witness socket has the sentinel, the kernel has delivered all
  // three frames to every socket on the interface.
  EXPECT_EQ(frames_until(witness, sentinel).size(), 2u);
  EXPECT_FALSE(rx.receive(0us).has_value()) << "a socket with no filters received a frame";
  // Error frames pass CAN_RAW_ERR_FILTER, which the frame filters leave alone.
  cansend(iface.name(), "20000040#0000000000000000");
  const auto ev = rx.receive(kReceiveTimeout);
  ASSERT_TRUE(ev.has_value());
  ASSERT_TRUE(std::holds_alternative<BusErrorEvent>(*ev));
  EXPECT_EQ(std::get<BusErrorEvent>(*ev).kind, BusErrorKind::kBusOff);
  // accept_all() restores everything.
  rx.accept_all();
  tx.send(CanFrame::classic(0x321, {3}));
  const auto f = rx.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->frame, CanFrame::classic(0x321, {3}));
}

// --- error frames -------------------------------------------------------------

TEST(SocketCanVcan, ErrorFramesArriveAsTypedEvents) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus rx(iface.name());
  const std::vector<std::pair<std::string, BusErrorKind>> cases = {
      {"20000040#0000000000000000", BusErrorKind::kBusOff},
      {"20000004#0020000000000000", BusErrorKind::kErrorPassive},    // data[1] TX passive
      {"20000004#0004000000000000", BusErrorKind::kErrorWarning},    // data[1] RX warning
      {"20000004#0001000000000000", BusErrorKind::kControllerProblem},  // RX overflow
      {"20000008#0000040800000000", BusErrorKind::kProtocolViolation},
      {"20000020#0000000000000000", BusErrorKind::kNoAck},
      {"20000002#0500000000000000", BusErrorKind::kLostArbitration},
      {"20000010#0000000004000000", BusErrorKind::kTransceiverProblem},
      {"20000100#0000000000000000", BusErrorKind::kRestarted},
  };
  for (const auto& [text, kind] : cases) {
    cansend(iface.name(), text);
    const auto ev = rx.receive(kReceiveTimeout);
    ASSERT_TRUE(ev.has_value()) << text;
    ASSERT_TRUE(std::holds_alternative<BusErrorEvent>(*ev)) << text << " arrived as a frame";
    const auto& e = std::get<BusErrorEvent>(*ev);
    EXPECT_EQ(e.kind, kind) << text << ": " << e.description;
    EXPECT_EQ(e.description.rfind(iface.name() + ": ", 0), 0u) << e.description;
    EXPECT_GT(e.timestamp.count(), 0) << text;
  }
}

TEST(SocketCanVcan, ErrorMaskZeroSuppressesErrorEvents) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus rx(iface.name(), {.error_mask = 0});
  cansend(iface.name(), "20000040#0000000000000000");
  cansend(iface.name(), "123#01");
  const auto ev = rx.receive(kReceiveTimeout);
  ASSERT_TRUE(ev.has_value());
  ASSERT_TRUE(std::holds_alternative<ReceivedFrame>(*ev)) << "error frame delivered despite mask 0";
  EXPECT_EQ(std::get<ReceivedFrame>(*ev).frame, CanFrame::classic(0x123, {1}));
}

// --- timestamps ---------------------------------------------------------------

TEST(SocketCanVcan, ReceiveTimestampsAreMonotonicAndInsideTheSendReceiveWindow) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus tx(iface.name()), rx(iface.name());
  auto wall = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch());
  };
  std::chrono::nanoseconds previous{0};
  for (int i = 0; i < 50; ++i) {
    const auto before = wall();
    tx.send(CanFrame::classic(0x100, {static_cast<std::uint8_t>(i)}));
    const auto got = rx.receive_frame(kReceiveTimeout);
    const auto after = wall();
    ASSERT_TRUE(got.has_value()) << i;
    EXPECT_EQ(got->frame.data[0], i);
    // The kernel stamps the frame on CLOCK_REALTIME between our send and our
    // receive (1 ms slack for a clock step by NTP).
    EXPECT_GE(got->timestamp, before - 1ms) << i;
    EXPECT_LE(got->timestamp, after + 1ms) << i;
    EXPECT_GE(got->timestamp, previous) << i;
    previous = got->timestamp;
  }
}

// --- receive-own and loopback switches -------------------------------------------

TEST(SocketCanVcan, ReceiveOwnMessagesOnlyWhenAsked) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus own(iface.name(), {.receive_own_messages = true});
  SocketCanBus plain(iface.name());
  own.send(CanFrame::classic(0x111, {1}));
  auto got = own.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x111, {1}));
  EXPECT_EQ(plain.receive_frame(kReceiveTimeout)->frame, CanFrame::classic(0x111, {1}));

  // `plain` sends, then `own` sends: the first frame `plain` gets is own's,
  // so it never received its own frame.
  plain.send(CanFrame::classic(0x222, {2}));
  own.send(CanFrame::classic(0x333, {3}));
  got = plain.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x333, {3}));
  // `own` saw plain's frame, then its own.
  EXPECT_EQ(own.receive_frame(kReceiveTimeout)->frame, CanFrame::classic(0x222, {2}));
  EXPECT_EQ(own.receive_frame(kReceiveTimeout)->frame, CanFrame::classic(0x333, {3}));
}

TEST(SocketCanVcan, LoopbackOffHidesFramesFromOtherLocalSockets) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus quiet(iface.name(), {.loopback = false});
  SocketCanBus normal(iface.name()), listener(iface.name());
  quiet.send(CanFrame::classic(0x444, {4}));   // goes to the (virtual) wire only
  normal.send(CanFrame::classic(0x555, {5}));
  const auto got = listener.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x555, {5}));
  // The quiet socket still receives other sockets' frames.
  EXPECT_EQ(quiet.receive_frame(kReceiveTimeout)->frame, CanFrame::classic(0x555, {5}));
}

// --- setup errors ---------------------------------------------------------------

TEST(SocketCanVcan, MissingInterfaceIsNamedWithTheCommandThatCreatesIt) {
  try {
    SocketCanBus bus("vcan99");
    FAIL() << "vcan99 opened";
  } catch (const CanBusError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m, socketcan_messages::missing_interface("vcan99"));
    EXPECT_NE(m.find("sudo ip link add dev vcan99 type vcan && sudo ip link set vcan99 up"), std::string::npos) << m;
  }
  try {
    SocketCanBus bus("can97");
    FAIL() << "can97 opened";
  } catch (const CanBusError& e) {
    EXPECT_NE(std::string(e.what()).find("sudo ip link set can97 type can bitrate 1000000"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(open_bus("vcan98"), CanBusError);
}

TEST(SocketCanVcan, NonCanInterfaceIsRejected) {
  try {
    SocketCanBus bus("lo");
    FAIL() << "opened lo as a CAN bus";
  } catch (const CanBusError& e) {
    EXPECT_NE(std::string(e.what()).find("lo is not a CAN interface"), std::string::npos) << e.what();
  }
}

TEST(SocketCanVcan, DownInterfaceIsAClearErrorOnOpenSendAndReceive) {
  REQUIRE_ROOT();
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus bus(iface.name());
  ASSERT_EQ(run({"ip", "link", "set", "dev", iface.name(), "down"}).first, 0);
  try {
    SocketCanBus again(iface.name());
    FAIL() << "opened a down interface";
  } catch (const CanBusError& e) {
    EXPECT_EQ(std::string(e.what()), socketcan_messages::interface_down(iface.name()));
  }
  try {
    bus.receive(kReceiveTimeout);
    FAIL() << "receive on a downed interface did not report it";
  } catch (const CanBusError& e) {
    EXPECT_NE(std::string(e.what()).find(iface.name() + " went down"), std::string::npos) << e.what();
  }
  try {
    bus.send(CanFrame::classic(0x1, {}));
    FAIL() << "send on a down interface succeeded";
  } catch (const CanBusError& e) {
    EXPECT_EQ(std::string(e.what()), socketcan_messages::interface_down(iface.name()));
  }
  // Up again, the same bus works.
  ASSERT_EQ(run({"ip", "link", "set", "dev", iface.name(), "up"}).first, 0);
  SocketCanBus peer(iface.name());
  peer.send(CanFrame::classic(0x2, {2}));
  const auto got = bus.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x2, {2}));
}

TEST(SocketCanVcan, FdNeedsAnFdInterfaceAndTheFdOption) {
  TestInterface classic(16);
  REQUIRE_INTERFACE(classic, 16);
  if (read_mtu(classic.name()) == 16) {
    try {
      SocketCanBus bus(classic.name(), {.fd = true});
      FAIL() << "fd accepted on an MTU 16 interface";
    } catch (const CanBusError& e) {
      EXPECT_EQ(std::string(e.what()), socketcan_messages::interface_not_fd(classic.name(), 16));
    }
  }
  TestInterface fd(72);
  REQUIRE_INTERFACE(fd, 72);
  SocketCanBus bus(fd.name());  // FD interface, FD option off
  const auto frame = CanFrame::fd_frame(0x123, pattern(64, 9));
  try {
    bus.send(frame);
    FAIL() << "FD frame sent without the fd option";
  } catch (const CanFrameError& e) {
    EXPECT_EQ(std::string(e.what()), socketcan_messages::fd_not_enabled(fd.name(), frame));
  }
  // A classic socket does not receive FD frames (the kernel filters them).
  SocketCanBus fd_tx(fd.name(), {.fd = true});
  fd_tx.send(frame);
  fd_tx.send(CanFrame::classic(0x124, {1}));
  const auto got = bus.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x124, {1}));
}

TEST(SocketCanVcan, FullTransmitQueueFailsAfterTheBoundWithTheClearError) {
  REQUIRE_ROOT();
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  // vcan never fills, but a FIFO qdisc of length 0 drops every frame, which
  // the CAN core reports to write() as ENOBUFS, like a full device queue.
  const auto [rc, out] = run({"tc", "qdisc", "add", "dev", iface.name(), "root", "pfifo", "limit", "0"});
  if (rc != 0) GTEST_SKIP() << "cannot install a pfifo qdisc (tc missing?): " << out;
  SocketCanBus bus(iface.name(), {.transmit_wait = 50ms});
  const auto start = std::chrono::steady_clock::now();
  try {
    bus.send(CanFrame::classic(0x123, {1, 2, 3}));
    FAIL() << "send into a dropping queue succeeded";
  } catch (const CanBusError& e) {
    EXPECT_EQ(std::string(e.what()),
              "transmit queue of " + iface.name() + " full for 50 ms: is any node ACKing / is the bus off? "
              "check `ip -details link show " + iface.name() + "`");
  }
  EXPECT_GE(std::chrono::steady_clock::now() - start, 50ms);  // it waited out the bound
  // With the queue back, sending works again.
  ASSERT_EQ(run({"tc", "qdisc", "del", "dev", iface.name(), "root"}).first, 0);
  SocketCanBus rx(iface.name());
  bus.send(CanFrame::classic(0x124, {4}));
  EXPECT_EQ(rx.receive_frame(kReceiveTimeout)->frame, CanFrame::classic(0x124, {4}));
}

// --- resources --------------------------------------------------------------------

TEST(SocketCanVcan, MovedBusKeepsItsSocketAndClosesItOnce) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus a(iface.name(), {.receive_own_messages = true});
  const int fd = a.native_handle();
  ASSERT_GE(fd, 0);
  {
    SocketCanBus b = std::move(a);
    EXPECT_EQ(a.native_handle(), -1);
    EXPECT_EQ(b.native_handle(), fd);
    EXPECT_THROW(a.send(CanFrame::classic(0x1, {})), CanBusError);
    b.send(CanFrame::classic(0x1, {1}));
    EXPECT_EQ(b.receive_frame(kReceiveTimeout)->frame, CanFrame::classic(0x1, {1}));
    EXPECT_GE(::fcntl(fd, F_GETFD), 0);
  }
  EXPECT_EQ(::fcntl(fd, F_GETFD), -1) << "socket not closed with its bus";
}

TEST(SocketCanVcan, KernelDropsOnAFullReceiveQueueAreCounted) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus tx(iface.name()), witness(iface.name());
  SocketCanBus rx(iface.name(), {.receive_buffer_bytes = 1});  // kernel minimum: a few frames
  constexpr int kSent = 50;
  for (int i = 0; i < kSent; ++i) tx.send(CanFrame::classic(0x100, {static_cast<std::uint8_t>(i)}));
  const CanFrame sentinel = CanFrame::classic(0x7EE, {});
  tx.send(sentinel);
  // When the witness (default buffer) has everything, the kernel is done
  // delivering to rx too.
  ASSERT_EQ(frames_until(witness, sentinel).size(), static_cast<std::size_t>(kSent));
  int received = 0;
  bool sentinel_kept = false;
  while (auto f = rx.receive_frame(0us)) {
    if (f->frame == sentinel) sentinel_kept = true;
    else ++received;
  }
  EXPECT_GT(received, 0);
  EXPECT_LT(received, kSent) << "a minimal receive buffer held every frame";
  // A frame queued after the drops carries the final drop count.
  const CanFrame after = CanFrame::classic(0x7ED, {});
  tx.send(after);
  const auto last = rx.receive_frame(kReceiveTimeout);
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->frame, after);
  EXPECT_EQ(static_cast<int>(rx.dropped_frames()) + received + (sentinel_kept ? 1 : 0), kSent + 1);
}

TEST(SocketCanVcan, OpenBusGivesASocketCanBus) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  auto bus = open_bus(iface.name() + ",own");
  EXPECT_EQ(bus->name(), iface.name());
  EXPECT_NE(dynamic_cast<SocketCanBus*>(bus.get()), nullptr);
  bus->send(CanFrame::classic(0x42, {0x42}));
  const auto got = bus->receive_frame(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x42, {0x42}));
}

TEST(SocketCanVcan, ReceiveTimesOutEmptyAndAcrossThreads) {
  TestInterface iface(16);
  REQUIRE_INTERFACE(iface, 16);
  SocketCanBus rx(iface.name()), tx(iface.name());
  EXPECT_FALSE(rx.receive(0us).has_value());
  EXPECT_FALSE(rx.receive(20ms).has_value());
  // A receive blocked in ppoll wakes for a frame sent from another thread.
  std::thread sender([&] {
    std::this_thread::sleep_for(50ms);
    tx.send(CanFrame::classic(0x77, {7}));
  });
  const auto got = rx.receive_frame(kReceiveTimeout);
  sender.join();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->frame, CanFrame::classic(0x77, {7}));
}
