// Integration over real kernel SocketCAN (label `vcan`; run in tools/vcan-vm):
// the master reads a constant wrench from an `ft-emu` process on vcan0,
// with this test as the SYNC producer (ft-emu samples on SYNC).
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "drivers/ati/ft_sensor_master.hpp"
#include "drivers/ati/gauge_model.hpp"
#include "drivers/can/bus_factory.hpp"
#include "drivers/process/child_process.hpp"

using namespace hil::ati;
using namespace std::chrono_literals;

namespace {

const char* iface() {
  const char* e = std::getenv("HIL_VCAN_IFACE");
  return e ? e : "vcan0";
}

/// ft-emu as a child process (its output in the test's); SIGTERM and
/// reaped on destruction.
class FtEmuProcess {
 public:
  explicit FtEmuProcess(std::vector<std::string> args) : child_("ft-emu", with_path(std::move(args)), options()) {}
  /// SIGTERM, then SIGKILL after 20 s; the exit status (128 + signal when killed).
  int stop() { return child_.stop(SIGTERM, 20s); }
  bool running() { return child_.running(); }

 private:
  static std::vector<std::string> with_path(std::vector<std::string> args) {
    args.insert(args.begin(), FT_EMU_PATH);
    return args;
  }
  static hil::process::ChildOptions options() {
    hil::process::ChildOptions o;
    o.inherit_output = true;
    return o;
  }
  hil::process::ChildProcess child_;
};

FtSensorMasterConfig vm_config(std::uint8_t base, bool streaming) {
  FtSensorMasterConfig c;
  c.base = base;
  c.streaming = streaming;
  c.reply_timeout = 500ms;  // the VM is slow; start() also waits for ft-emu to come up
  c.attempts = 40;
  return c;
}

Vector6d quantisation_bound(const Matrix6d& k) {
  Vector6d b;
  for (int r = 0; r < 6; ++r) b(r) = 0.5 * k.row(r).cwiseAbs().sum() + 1e-9;
  return b;
}

}  // namespace

TEST(FtEmuVcan, PolledMasterReadsConstantWrenchFromFtEmuProcess) {
  auto bus = hil::can::open_bus(iface());
  FtEmuProcess emu({"--can", iface(), "--base", "0x01", "--wrench", "10,-20,30,0.5,-0.25,1.5",
                    "--log-level", "warn"});
  ASSERT_TRUE(emu.running());
  FtSensorMaster master(*bus, vm_config(0x01, false));
  const auto& info = master.start();
  EXPECT_EQ(info.serial, "FTEMU001");
  const auto model = GaugeModel::mini45_like();  // the model ft-emu runs
  EXPECT_EQ(info.calibration, model.calibration());
  master.set_bias(model.offset_counts());
  const Vector6d tol = quantisation_bound(info.si_matrix);
  Vector6d want;
  want << 10, -20, 30, 0.5, -0.25, 1.5;
  for (int k = 0; k < 20; ++k) {
    bus->send(hil::can::CanFrame::classic(kSyncCobId, {}));
    const auto s = master.read_sample(2s);
    ASSERT_EQ(s.status, SampleStatus::kOk) << "cycle " << k << ": " << s.describe();
    const Vector6d d = (s.wrench.as_vector() - want).cwiseAbs();
    for (int r = 0; r < 6; ++r) EXPECT_LE(d(r), tol(r)) << "cycle " << k << " axis " << r;
  }
  EXPECT_EQ(emu.stop(), 0);  // clean exit on SIGTERM
}

TEST(FtEmuVcan, StreamingFtEmuSendsSamplesOnSync) {
  auto bus = hil::can::open_bus(iface());
  FtEmuProcess emu({"--can", iface(), "--base", "0x02", "--wrench", "-5,5,-100,0,0,-2", "--stream",
                    "--log-level", "warn"});
  ASSERT_TRUE(emu.running());
  FtSensorMaster master(*bus, vm_config(0x02, true));
  const auto& info = master.start();
  master.set_bias(GaugeModel::mini45_like().offset_counts());
  const Vector6d tol = quantisation_bound(info.si_matrix);
  Vector6d want;
  want << -5, 5, -100, 0, 0, -2;
  for (int k = 0; k < 10; ++k) {
    master.request();  // arms the wait; sends nothing
    bus->send(hil::can::CanFrame::classic(kSyncCobId, {}));
    std::optional<FtSample> s;
    const auto deadline = std::chrono::steady_clock::now() + 2s;
    while (!s && std::chrono::steady_clock::now() < deadline) {
      if (auto rx = bus->receive_frame(100ms)) master.handle(rx->frame);
      s = master.poll_result();
    }
    ASSERT_TRUE(s) << "no streamed sample in cycle " << k;
    ASSERT_EQ(s->status, SampleStatus::kOk) << s->describe();
    EXPECT_LE((s->wrench.as_vector() - want).cwiseAbs().maxCoeff(), tol.maxCoeff());
  }
  EXPECT_EQ(emu.stop(), 0);
}
