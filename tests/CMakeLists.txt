# Tests mirror the source tree. Unit tests need no kernel CAN; tests that
# need real SocketCAN carry the CTest label `vcan` (tools/test runs them in
# the vcan VM where the kernel has no CAN).
add_subdirectory(drivers)
