// Include-hygiene probe (tests/include_hygiene/CMakeLists.txt): compiles
// only in a target that links the library owning this header.
#include "plant/plant_config.hpp"

int hil_include_probe_plant_config() { return 0; }
