// libFuzzer target: the emulated CiA 401 analogue input module (device
// side) fed arbitrary frames and input codes: SDO server on its object
// dictionary (0x6401, 0x6421, 0x6424/0x6425 limits, PDO mapping), NMT,
// SYNC, heartbeat consumer, EMCY on over-range. Never throws from handle(),
// never sends an invalid frame.
#include <array>

#include "drivers/cia401/analog_input_module.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 3);
  fuzz::FuzzBus bus(source);
  cia401::AnalogInputModule module(bus);
  module.start(source.now_us());
  int k = 0;
  while (auto f = source.next()) {
    if (++k % 4 == 0) {
      const std::int16_t c = static_cast<std::int16_t>((f->data[0] << 8) | f->data[1]);
      module.set_input_codes({c, static_cast<std::int16_t>(-c), static_cast<std::int16_t>(c / 2)});
    }
    module.handle(*f, source.now_us());
    module.process(source.now_us());
  }
  return 0;
}
