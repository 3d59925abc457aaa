// Include-hygiene probe (tests/include_hygiene/CMakeLists.txt): compiles
// only in a target that links the library owning this header.
#include "control/types.hpp"

int hil_include_probe_control_types() { return 0; }
