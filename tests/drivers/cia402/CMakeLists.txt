# tests for drivers/cia402
add_executable(cia402_unit_tests
  cia402_drive_test.cpp
  cia402_master_test.cpp
  drive_eds_test.cpp
  power_state_machine_test.cpp
  scaling_test.cpp
)
target_link_libraries(cia402_unit_tests PRIVATE hil::cia402 GTest::gtest_main)
target_compile_definitions(cia402_unit_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cia402_unit_tests DISCOVERY_MODE PRE_TEST)
