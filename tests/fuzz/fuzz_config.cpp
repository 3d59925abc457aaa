// libFuzzer target: the scenario loaders. A scenario file is read by the
// plant (parse_plant_config) and by the controller
// (parse_controller_config); arbitrary text must give a configuration or
// a hil::Error naming what is wrong, never another exception or a crash.
#include <string>

#include "hil/controller/controller_config.hpp"
#include "plant/plant_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)hil::plant::parse_plant_config(text, "fuzz.toml");
  } catch (const hil::Error&) {
  }
  try {
    (void)hil::controller::parse_controller_config(text, "fuzz.toml");
  } catch (const hil::Error&) {
  }
  return 0;
}
