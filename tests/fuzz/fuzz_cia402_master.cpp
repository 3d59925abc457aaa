// libFuzzer target: the controller's CiA 402 drive master: the bring-up
// (SDO client transfers, boot-up wait) reading arbitrary replies, then the
// cyclic handle() of TPDOs, EMCY and heartbeats. Setup may throw the
// project's errors (hil::Error) and nothing else; the cycle never throws.
#include <cmath>
#include <cstdlib>

#include "drivers/cia402/cia402_master.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 1);
  fuzz::FuzzBus bus(source);
  cia402::DriveMasterConfig c;
  c.node_id = 1;
  c.sdo_timeout = std::chrono::milliseconds(1);
  c.boot_timeout = std::chrono::milliseconds(1);
  c.load_counts_per_rev = (size > 0 && (data[0] & 0x80)) ? 1048576 : 0;
  cia402::Cia402Master master(bus, c);
  if (!fuzz::run_setup([&] { master.configure(); })) return 0;
  while (auto f = source.next()) {
    master.handle(*f, source.now_us());
    const auto& s = master.state();
    if (!std::isfinite(s.position_rad) || !std::isfinite(s.velocity_rad_s) || !std::isfinite(s.torque_actual_nm))
      std::abort();
  }
  return 0;
}
