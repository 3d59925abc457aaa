// libFuzzer target: the controller's CiA 401 master: configure() (boot-up
// wait, SDO writes and the identity check) reading arbitrary replies, then
// the cyclic handle() of TPDO1, EMCY and heartbeat. Setup throws hil::Error
// or succeeds; the cycle never throws.
#include "drivers/cia401/analog_input_master.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 3);
  fuzz::FuzzBus bus(source);
  cia401::AnalogInputMasterConfig c;
  c.boot_timeout = std::chrono::milliseconds(1);
  c.sdo_timeout = std::chrono::milliseconds(1);
  cia401::AnalogInputMaster master(bus, c);
  if (!fuzz::run_setup([&] { master.configure(); })) return 0;
  while (auto f = source.next()) {
    master.begin_cycle();
    master.handle(*f, source.now_us());
  }
  return 0;
}
