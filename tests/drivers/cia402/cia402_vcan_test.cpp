// Integration over kernel SocketCAN (label vcan; run in tools/vcan-vm):
// two `drive-emu` processes, the master `cia402_test_master` as a child
// process, `candump -l` recording the bus.
//   1. bring-up: the log shows reset node, boot-up, SDO configuration
//      (mode 10), NMT start, controlword 0x06 / 0x07 / 0x0F answered by the
//      statusword patterns, cyclic SYNC/RPDO/TPDO, clean shutdown.
//   2. killing the master (SIGKILL) makes both drives fault: node 1 by SYNC
//      loss (EMCY 0x8100), node 2 (SYNC supervision off) by the heartbeat
//      timeout (EMCY 0x8130 naming node 0x7F), each followed by a TPDO2
//      with the fault statusword and torque actual 0.
//   3. a generic master (raw frames: NMT start, the controlword walk over
//      RPDO1, SYNC every 100 ms, 0x1006 never written) runs a drive-emu
//      with its defaults without a fault, and the load moves by the time
//      that passed between the SYNCs.
// The VM is slow: timeouts are generous (SYNC loss 25 periods, master
// heartbeat 300 ms). The logs stay in the printed temporary folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "drivers/can/bus_factory.hpp"
#include "drivers/can/candump_format.hpp"
#include "drivers/process/child_process.hpp"

namespace hil::cia402 {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using hil::process::ChildProcess;
using hil::process::read_text;

std::string iface() {
  const char* e = std::getenv("HIL_VCAN_IFACE");
  return e ? e : "vcan0";
}

std::uint16_t u16(const can::CanFrame& f, std::size_t i) {
  return static_cast<std::uint16_t>(f.data[i] | (f.data[i + 1] << 8));
}
std::int16_t i16(const can::CanFrame& f, std::size_t i) { return static_cast<std::int16_t>(u16(f, i)); }
std::int32_t i32(const can::CanFrame& f, std::size_t i) {
  return static_cast<std::int32_t>(u16(f, i) | (static_cast<std::uint32_t>(u16(f, i + 2)) << 16));
}

/// `argv` (argv[0] a path, or a name looked up in PATH) with stdout to
/// `dir/<stem>.out` and stderr to `dir/<stem>.err`, run in `cwd` if given.
std::unique_ptr<ChildProcess> start(std::vector<std::string> argv, const fs::path& dir,
                                    const std::string& stem, const std::string& cwd = {}) {
  hil::process::ChildOptions o;
  o.stdout_path = (dir / (stem + ".out")).string();
  o.stderr_path = (dir / (stem + ".err")).string();
  o.cwd = cwd;
  o.search_path = true;
  return std::make_unique<ChildProcess>(stem, std::move(argv), o);
}

constexpr std::uint32_t kMarkerId = 0x1FFFF0AA;  // extended: no CANopen node reacts

// candump -l in its own folder; ready once the kernel lists its receiver.
class Recorder {
 public:
  explicit Recorder(const fs::path& dir) : dir_(dir) {
    const std::size_t before = receivers();
    child_ = start({"candump", "-l", iface()}, dir, "candump", dir.string());
    for (int i = 0; i < 500 && receivers() <= before; ++i) std::this_thread::sleep_for(10ms);
    std::this_thread::sleep_for(100ms);
  }
  /// Stops candump (SIGINT flushes the log) and returns the entries.
  std::vector<can::LogEntry> finish() {
    child_->stop(SIGINT, 5s);
    std::vector<can::LogEntry> out;
    for (const auto& e : fs::directory_iterator(dir_)) {
      if (e.path().filename().string().rfind("candump-", 0) != 0) continue;
      log_path_ = e.path();
      std::ifstream in(e.path());
      std::string line;
      while (std::getline(in, line)) {
        if (auto entry = can::parse_any_line(line)) out.push_back(*entry);
      }
    }
    return out;
  }
  fs::path log_path() const { return log_path_; }

 private:
  static std::size_t receivers() {
    std::ifstream in("/proc/net/can/rcvlist_all");
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) {
      if (line.find(iface()) != std::string::npos) ++n;
    }
    return n;
  }
  fs::path dir_;
  fs::path log_path_;
  std::unique_ptr<ChildProcess> child_;
};

fs::path make_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("cia402-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  std::cout << "[ logs     ] " << d << "\n";
  return d;
}

std::unique_ptr<ChildProcess> start_drive(const fs::path& dir, int node,
                                          const std::string& sync_factor) {
  return start({DRIVE_EMU_PATH, "--can", iface(), "--node-id", std::to_string(node),
                "--sync-timeout-factor", sync_factor, "--log-level", "info"},
               dir, "drive" + std::to_string(node));
}

// Index of the first entry at or after `from` that satisfies `pred`; npos if none.
template <class Pred>
std::size_t find_from(const std::vector<can::LogEntry>& log, std::size_t from, Pred pred) {
  for (std::size_t i = from; i < log.size(); ++i) {
    if (pred(log[i].frame)) return i;
  }
  return std::string::npos;
}

bool is(const can::CanFrame& f, std::uint32_t id) { return !f.extended && f.id == id; }

// Waits (up to 30 s: the VM may take seconds to start a process) for the
// boot-up message of `node` on `bus`.
bool wait_for_boot_up(can::CanBus& bus, std::uint8_t node) {
  for (auto until = std::chrono::steady_clock::now() + 30s; std::chrono::steady_clock::now() < until;) {
    const auto rf = bus.receive_frame(std::chrono::microseconds(100'000));
    if (rf && is(rf->frame, 0x700u + node) && rf->frame.length == 1 && rf->frame.data[0] == 0) return true;
  }
  return false;
}

class Cia402Vcan : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      probe_ = can::open_bus(iface());
    } catch (const std::exception& e) {
      GTEST_SKIP() << "no " << iface() << " (" << e.what() << "); run in tools/vcan-vm";
    }
  }
  std::unique_ptr<can::CanBus> probe_;
};

TEST_F(Cia402Vcan, BringUpOfTwoDriveEmuProcessesShowsTheExpectedSequenceInCandumpLog) {
  const fs::path dir = make_dir("bringup");
  Recorder rec(dir);
  auto d1 = start_drive(dir, 1, "25");
  auto d2 = start_drive(dir, 2, "25");
  std::this_thread::sleep_for(300ms);
  auto master = start({TEST_MASTER_PATH, "--can", iface(), "--nodes", "1,2", "--cycles", "250",
                       "--heartbeat-timeout-ms", "300"},
                      dir, "master");
  const auto rc = master->wait_for(120s);
  EXPECT_EQ(rc, std::optional<int>(0)) << read_text((dir / "master.err").string());
  EXPECT_NE(read_text((dir / "master.out").string()).find("READY"), std::string::npos);
  EXPECT_NE(read_text((dir / "master.out").string()).find("DONE"), std::string::npos);
  EXPECT_EQ(d1->stop(SIGTERM, 10s), 0) << "drive-emu exits cleanly on SIGTERM";
  EXPECT_EQ(d2->stop(SIGINT, 10s), 0) << "drive-emu exits cleanly on SIGINT";
  const auto log = rec.finish();
  std::cout << "[ candump  ] " << rec.log_path() << " (" << log.size() << " frames)\n";
  ASSERT_GT(log.size(), 500u);

  for (std::uint8_t n : {std::uint8_t{1}, std::uint8_t{2}}) {
    SCOPED_TRACE("node " + std::to_string(n));
    std::size_t i = find_from(log, 0, [&](auto& f) {
      return is(f, 0x000) && f.length == 2 && f.data[0] == 0x81 && f.data[1] == n;
    });
    ASSERT_NE(i, std::string::npos) << "NMT reset node";
    i = find_from(log, i, [&](auto& f) { return is(f, 0x700u + n) && f.length == 1 && f.data[0] == 0; });
    ASSERT_NE(i, std::string::npos) << "boot-up after the reset";
    const std::size_t read_type = find_from(log, i, [&](auto& f) {
      return is(f, 0x600u + n) && f.data[0] == 0x40 && u16(f, 1) == 0x1000;
    });
    ASSERT_NE(read_type, std::string::npos) << "SDO upload of 0x1000";
    const std::size_t mode = find_from(log, read_type, [&](auto& f) {
      return is(f, 0x600u + n) && f.data[0] == 0x2F && u16(f, 1) == 0x6060 && f.data[4] == 10;
    });
    ASSERT_NE(mode, std::string::npos) << "SDO download 0x6060 = 10";
    const std::size_t mode_ok = find_from(log, mode, [&](auto& f) {
      return is(f, 0x580u + n) && f.data[0] == 0x60 && u16(f, 1) == 0x6060;
    });
    ASSERT_NE(mode_ok, std::string::npos) << "SDO download confirmed";
    const std::size_t start = find_from(log, mode_ok, [&](auto& f) {
      return is(f, 0x000) && f.length == 2 && f.data[0] == 0x01 && f.data[1] == n;
    });
    ASSERT_NE(start, std::string::npos) << "NMT start";
    std::size_t at = start;
    struct Step {
      std::uint16_t cw;
      std::uint16_t mask, value;
    };
    for (const Step s : {Step{0x06, 0x6F, 0x21}, Step{0x07, 0x6F, 0x23}, Step{0x0F, 0x6F, 0x27}}) {
      at = find_from(log, at, [&](auto& f) { return is(f, 0x200u + n) && f.length == 4 && u16(f, 0) == s.cw; });
      ASSERT_NE(at, std::string::npos) << "RPDO1 controlword 0x" << std::hex << s.cw;
      const std::size_t answer = find_from(log, at, [&](auto& f) {
        return is(f, 0x280u + n) && f.length == 4 && (u16(f, 0) & s.mask) == s.value;
      });
      ASSERT_NE(answer, std::string::npos) << "statusword answering 0x" << std::hex << s.cw;
    }
    const std::size_t tpdo1 = find_from(log, at, [&](auto& f) { return is(f, 0x180u + n) && f.length == 8; });
    EXPECT_NE(tpdo1, std::string::npos) << "TPDO1 in cyclic operation";
    const std::size_t qs = find_from(log, at, [&](auto& f) { return is(f, 0x200u + n) && u16(f, 0) == 0x02; });
    ASSERT_NE(qs, std::string::npos) << "shutdown: quick stop";
    const std::size_t dv = find_from(log, qs, [&](auto& f) { return is(f, 0x200u + n) && u16(f, 0) == 0x00; });
    ASSERT_NE(dv, std::string::npos) << "shutdown: disable voltage";
    const std::size_t stop = find_from(log, dv, [&](auto& f) {
      return is(f, 0x000) && f.length == 2 && f.data[0] == 0x02 && f.data[1] == n;
    });
    EXPECT_NE(stop, std::string::npos) << "shutdown: NMT stop";
    EXPECT_EQ(find_from(log, 0, [&](auto& f) { return is(f, 0x080u + n); }), std::string::npos)
        << "no EMCY during a clean run";
  }
  EXPECT_NE(find_from(log, 0, [](auto& f) { return is(f, 0x77F); }), std::string::npos)
      << "master heartbeat";
}

TEST_F(Cia402Vcan, KillingTheMasterMakesBothDrivesFaultWithEmcyAndZeroTorque) {
  const fs::path dir = make_dir("kill");
  Recorder rec(dir);
  auto d1 = start_drive(dir, 1, "25");  // SYNC loss after 100 ms
  auto d2 = start_drive(dir, 2, "0");   // SYNC supervision off: heartbeat only
  std::this_thread::sleep_for(300ms);
  auto master = start({TEST_MASTER_PATH, "--can", iface(), "--nodes", "1,2", "--cycles", "0",
                       "--heartbeat-timeout-ms", "300", "--offset-nm", "3", "--amplitude-nm", "1"},
                      dir, "master");
  bool ready = false;
  for (int i = 0; i < 1200 && !ready && master->running(); ++i) {
    std::this_thread::sleep_for(50ms);
    ready = read_text((dir / "master.out").string()).find("READY") != std::string::npos;
  }
  ASSERT_TRUE(ready) << read_text((dir / "master.err").string());
  std::this_thread::sleep_for(500ms);
  master->signal(SIGKILL);
  EXPECT_EQ(master->wait_for(10s), std::optional<int>(128 + SIGKILL));
  std::this_thread::sleep_for(2s);  // > heartbeat timeout, also in the slow VM
  d1->stop(SIGTERM, 10s);
  d2->stop(SIGTERM, 10s);
  const auto log = rec.finish();
  std::cout << "[ candump  ] " << rec.log_path() << " (" << log.size() << " frames)\n";

  // The master's last frame.
  std::size_t last_master = std::string::npos;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const auto& f = log[i].frame;
    if (is(f, 0x080) || is(f, 0x77F) || is(f, 0x201) || is(f, 0x202)) last_master = i;
  }
  ASSERT_NE(last_master, std::string::npos);

  struct Expect {
    std::uint8_t node;
    std::uint16_t emcy_code;
  };
  for (const Expect e : {Expect{1, 0x8100}, Expect{2, 0x8130}}) {
    SCOPED_TRACE("node " + std::to_string(e.node));
    // Before the kill the drive was enabled (its last TPDO2, sent on the
    // statusword change, says Operation enabled) and commanded torque (the
    // master's last RPDO1 carries the 3 N·m offset). TPDO2 goes out on a
    // statusword change only, so the torque actual shows at the fault.
    std::size_t before = std::string::npos, command = std::string::npos;
    for (std::size_t i = 0; i < last_master; ++i) {
      if (is(log[i].frame, 0x280u + e.node) && log[i].frame.length == 4) before = i;
      if (is(log[i].frame, 0x200u + e.node) && log[i].frame.length == 4) command = i;
    }
    ASSERT_NE(before, std::string::npos);
    ASSERT_NE(command, std::string::npos);
    EXPECT_EQ(u16(log[before].frame, 0) & 0x6F, 0x27) << "Operation enabled before the kill";
    EXPECT_GT(i16(log[command].frame, 2), 0) << "target torque before the kill";

    const std::size_t emcy = find_from(log, last_master, [&](auto& f) {
      return is(f, 0x080u + e.node) && f.length == 8 && u16(f, 0) == e.emcy_code;
    });
    ASSERT_NE(emcy, std::string::npos) << "EMCY 0x" << std::hex << e.emcy_code;
    if (e.node == 2) {
      EXPECT_EQ(log[emcy].frame.data[3], 0x7F) << "names the lost master";
    }
    const double delay_s = log[emcy].timestamp_s - log[last_master].timestamp_s;
    std::cout << "[ measured ] node " << int(e.node) << ": EMCY 0x" << std::hex << e.emcy_code
              << std::dec << " " << delay_s * 1e3 << " ms after the master's last frame\n";
    // Within the supervision time (100 ms SYNC / 300 ms heartbeat) plus a
    // generous allowance for the slow VM.
    EXPECT_LT(delay_s, (e.node == 1 ? 0.1 : 0.3) + 1.0);

    const std::size_t zero = find_from(log, last_master, [&](auto& f) {
      return is(f, 0x280u + e.node) && f.length == 4 && (u16(f, 0) & 0x4F) == 0x0F &&
             i16(f, 2) == 0;
    });
    ASSERT_NE(zero, std::string::npos) << "TPDO2: Fault reaction active with torque actual 0";
    const std::size_t fault = find_from(log, zero, [&](auto& f) {
      return is(f, 0x280u + e.node) && f.length == 4 && (u16(f, 0) & 0x4F) == 0x08 && i16(f, 2) == 0;
    });
    EXPECT_NE(fault, std::string::npos) << "TPDO2: Fault with torque actual 0";
  }
}

// Issue 14. drive-emu with its defaults (0x1006 = 0, 0x2000 = 3) and a load
// J = 0.5 kg·m², B = 0: with 1 N·m (10 ‰ of 100 N·m) from SYNC a to SYNC b,
// q̇(b) = τ/J · (t_b − t_a) with t the time between the SYNCs as drive-emu
// saw them; candump's timestamps of the same SYNCs stand in for them (their
// difference is scheduling jitter of a few ms against ~1 s: 10 % tolerance;
// integrating 4 ms per SYNC instead would give 4 % of it).
TEST_F(Cia402Vcan, GenericMasterWithSyncEvery100msNeverWriting1006RunsDriveEmuDefaults) {
  const fs::path dir = make_dir("generic");
  Recorder rec(dir);
  auto drive = start({DRIVE_EMU_PATH, "--can", iface(), "--node-id", "1", "--inertia-kgm2", "0.5",
                      "--viscous-nms", "0", "--log-level", "info"},
                     dir, "drive1");
  ASSERT_TRUE(wait_for_boot_up(*probe_, 1)) << read_text((dir / "drive1.err").string());
  probe_->send(can::CanFrame::classic(0x000, {0x01, 0x01}));  // NMT start node 1
  auto cycle = [&](std::uint16_t cw, std::int16_t torque_permille) {
    const auto t = static_cast<std::uint16_t>(torque_permille);
    probe_->send(can::CanFrame::classic(0x201, {std::uint8_t(cw), std::uint8_t(cw >> 8),
                                                std::uint8_t(t), std::uint8_t(t >> 8)}));
    std::this_thread::sleep_for(100ms);
    probe_->send(can::CanFrame::classic(0x080, std::span<const std::uint8_t>{}));
  };
  cycle(0x06, 0);
  cycle(0x07, 0);
  cycle(0x0F, 0);
  for (int k = 0; k < 10; ++k) cycle(0x0F, 10);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(drive->stop(SIGTERM, 10s), 0);
  const auto log = rec.finish();
  std::cout << "[ candump  ] " << rec.log_path() << " (" << log.size() << " frames)\n";

  EXPECT_EQ(find_from(log, 0, [](auto& f) { return is(f, 0x081); }), std::string::npos) << "no EMCY";
  std::size_t last_status = std::string::npos;
  for (std::size_t i = 0; i < log.size(); ++i)
    if (is(log[i].frame, 0x281) && log[i].frame.length == 4) last_status = i;
  ASSERT_NE(last_status, std::string::npos);
  EXPECT_EQ(u16(log[last_status].frame, 0) & 0x6F, 0x27) << "still Operation enabled";

  // SYNC a: the first after the first RPDO1 with 10 ‰; SYNC b: the last.
  const std::size_t torque = find_from(log, 0, [](auto& f) {
    return is(f, 0x201) && f.length == 4 && i16(f, 2) == 10;
  });
  ASSERT_NE(torque, std::string::npos);
  const std::size_t a = find_from(log, torque, [](auto& f) { return is(f, 0x080) && f.length == 0; });
  std::size_t b = std::string::npos;
  for (std::size_t i = 0; i < log.size(); ++i)
    if (is(log[i].frame, 0x080) && log[i].frame.length == 0) b = i;
  ASSERT_NE(a, std::string::npos);
  ASSERT_GT(b, a);
  const std::size_t tpdo1 = find_from(log, b, [](auto& f) { return is(f, 0x181) && f.length == 8; });
  ASSERT_NE(tpdo1, std::string::npos) << "TPDO1 of the last SYNC";
  const double rad_per_count = 2.0 * 3.14159265358979323846 / 156400.0;
  const double elapsed_s = log[b].timestamp_s - log[a].timestamp_s;
  const double velocity_rad_s = i32(log[tpdo1].frame, 4) * rad_per_count;
  const double position_rad = i32(log[tpdo1].frame, 0) * rad_per_count;
  std::cout << "[ measured ] " << elapsed_s * 1e3 << " ms between SYNC a and b: velocity " << velocity_rad_s
            << " rad/s (expected " << 2.0 * elapsed_s << "), position " << position_rad << " rad (expected "
            << elapsed_s * elapsed_s << ")\n";
  EXPECT_NEAR(velocity_rad_s, 2.0 * elapsed_s, 0.1 * 2.0 * elapsed_s);  // τ/J = 2 rad/s²
  EXPECT_NEAR(position_rad, elapsed_s * elapsed_s, 0.2 * elapsed_s * elapsed_s);  // τ t² / (2J)
}

}  // namespace
}  // namespace hil::cia402
