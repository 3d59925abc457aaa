# Unit tests: no kernel CAN needed.
add_executable(can_unit_tests
  bus_factory_test.cpp
  can_frame_test.cpp
  candump_format_test.cpp
  loopback_bus_test.cpp
  socketcan_bus_test.cpp
)
target_link_libraries(can_unit_tests PRIVATE hil::can GTest::gtest_main)
gtest_discover_tests(can_unit_tests DISCOVERY_MODE PRE_TEST)

# Integration tests over kernel SocketCAN and can-utils (label vcan; run in
# tools/vcan-vm where the kernel has no CAN).
add_executable(can_vcan_tests
  socketcan_vcan_test.cpp
)
target_link_libraries(can_vcan_tests PRIVATE hil::can GTest::gtest_main Threads::Threads)
gtest_discover_tests(can_vcan_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS vcan)
