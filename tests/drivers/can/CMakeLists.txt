add_executable(can_unit_tests
  can_frame_test.cpp
  candump_format_test.cpp
  loopback_bus_test.cpp
)
target_link_libraries(can_unit_tests PRIVATE hil::can GTest::gtest_main)
gtest_discover_tests(can_unit_tests DISCOVERY_MODE PRE_TEST)
