// Include-hygiene probe (tests/include_hygiene/CMakeLists.txt): compiles
// only in a target that links the library owning this header.
#include "drivers/can/can_frame.hpp"

int hil_include_probe_drivers_can() { return 0; }
