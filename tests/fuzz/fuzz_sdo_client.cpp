// libFuzzer target: the SDO client (master side, CiA 301 7.2.4) reading
// arbitrary replies: expedited and segmented uploads, a segmented
// download. A transfer either returns or throws SdoAbort / hil::Error.
#include <cstdlib>
#include <vector>

#include "drivers/canopen/sdo_client.hpp"
#include "fuzz_bus.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  fuzz::FrameSource source(data, size, 1);
  fuzz::FuzzBus bus(source);
  canopen::SdoClient client(bus, 1, std::chrono::milliseconds(1));
  const std::vector<std::uint8_t> block(21, 0xA5);
  for (int round = 0; round < 8; ++round) {
    try {
      switch (round % 4) {
        case 0: {
          const auto bytes = client.upload(0x1008, 0);
          if (bytes.size() > (1u << 20)) std::abort();  // an upload the server never announced
          break;
        }
        case 1: client.download(0x2001, 1, block); break;
        case 2: (void)client.read<std::uint32_t>(0x1000, 0); break;
        default: client.write<std::uint16_t>(0x1017, 0, 50); break;
      }
    } catch (const fuzz::InputExhausted&) {
      return 0;
    } catch (const hil::Error&) {
    }
  }
  return 0;
}
