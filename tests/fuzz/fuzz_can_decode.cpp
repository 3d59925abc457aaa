// libFuzzer target: can-decode's frame decoder (every frame named and
// described, never a throw, whatever the ID or bytes) and its log reader
// (the input as candump text: bad lines are counted, never fatal).
#include <sstream>
#include <string>

#include "fuzz_bus.hpp"
#include "tools/can-decode/frame_decoder.hpp"
#include "tools/can-decode/log_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hil;
  tools::CellBus cell;
  cell.load_counts_per_rev = (size > 0 && (data[0] & 0x80)) ? 1048576 : 0;
  if (size > 0 && (data[0] & 0x40)) cell.cia401_node = 3;
  {
    tools::FrameDecoder decoder(cell);
    fuzz::FrameSource source(data, size, 1);
    while (auto f = source.next()) {
      const auto d = decoder.decode(*f);
      if (d.name.empty()) std::abort();  // every frame gets a name
      (void)decoder.name(*f);
    }
  }
  tools::FrameDecoder decoder(cell);
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  std::ostringstream out, err;
  (void)tools::decode_log(in, out, err, decoder, true);
  return 0;
}
