// libFuzzer target: the controller's ATI master: start() (the bring-up's
// requests, reading arbitrary replies as the board's) and the cyclic
// request / handle / poll_result, polled and streaming. Start-up throws
// hil::Error or succeeds; the cycle never throws; a usable sample is finite.
#include <cmath>
#include <cstdlib>

#include "drivers/ati/ft_sensor_master.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 0x10);
  fuzz::FuzzBus bus(source);
  ati::FtSensorMasterConfig c;
  c.streaming = size > 0 && (data[0] & 0x80) != 0;
  c.reply_timeout = std::chrono::microseconds(1000);
  c.attempts = 1;
  ati::FtSensorMaster master(bus, c);
  if (!fuzz::run_setup([&] { master.start(); })) return 0;
  int k = 0;
  while (auto f = source.next()) {
    if (++k % 3 == 0) master.request();
    master.handle(*f);
    while (auto s = master.poll_result()) {
      if (s->usable() && (!std::isfinite(s->wrench.force_n.norm()) || !std::isfinite(s->wrench.torque_nm.norm())))
        std::abort();
    }
  }
  return 0;
}
