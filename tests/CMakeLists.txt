# Tests mirror the source tree. Unit tests need no kernel CAN; tests that
# need real SocketCAN carry the CTest label `vcan` (tools/test runs them in
# the vcan VM where the kernel has no CAN). Benchmarks (Google Benchmark)
# are built next to the tests as build/bin/bench_*; they are not tests.
add_subdirectory(drivers)
add_subdirectory(control)
add_subdirectory(plant)
add_subdirectory(hil)
add_subdirectory(vm)
add_subdirectory(tools)
add_subdirectory(include_hygiene)  # each target sees only what it links
option(HIL_FUZZ "Build the fuzz targets of tests/fuzz as libFuzzer binaries (needs clang; see tools/fuzz)" OFF)
add_subdirectory(fuzz)             # libFuzzer targets; their corpora replay as unit tests
