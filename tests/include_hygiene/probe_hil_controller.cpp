// Include-hygiene probe (tests/include_hygiene/CMakeLists.txt): compiles
// only in a target that links the library owning this header.
#include "hil/controller/controller_config.hpp"

int hil_include_probe_hil_controller() { return 0; }
