# tests for drivers/cia402
add_library(cia402_test_support INTERFACE)  # drive_bench.hpp, child_process.hpp
hil_library_includes(cia402_test_support tests/drivers/cia402)
target_link_libraries(cia402_test_support INTERFACE hil::cia402 hil::canopen hil::can)

add_executable(cia402_unit_tests
  cia402_drive_test.cpp
  cia402_master_test.cpp
  drive_eds_test.cpp
  drive_emu_load_test.cpp
  drive_emu_synced_load_test.cpp
  power_state_machine_test.cpp
  scaling_test.cpp
)
target_link_libraries(cia402_unit_tests PRIVATE hil::cia402 cia402_test_support drive_emu_load GTest::gtest_main)
target_compile_definitions(cia402_unit_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cia402_unit_tests DISCOVERY_MODE PRE_TEST)

# The master as a child process for the vcan tests (build/bin/cia402_test_master).
add_executable(cia402_test_master cia402_test_master.cpp)
target_link_libraries(cia402_test_master PRIVATE hil::cia402 hil::can CLI11::CLI11)

# Integration over kernel SocketCAN with drive-emu processes and candump -l
# (label vcan: tools/test runs it in tools/vcan-vm).
add_executable(cia402_vcan_tests cia402_vcan_test.cpp)
target_link_libraries(cia402_vcan_tests PRIVATE hil::can hil::process cia402_test_support GTest::gtest_main Threads::Threads)
target_compile_definitions(cia402_vcan_tests PRIVATE
  DRIVE_EMU_PATH="$<TARGET_FILE:drive-emu>"
  TEST_MASTER_PATH="$<TARGET_FILE:cia402_test_master>")
add_dependencies(cia402_vcan_tests drive-emu cia402_test_master)
gtest_discover_tests(cia402_vcan_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS vcan TIMEOUT 600)
