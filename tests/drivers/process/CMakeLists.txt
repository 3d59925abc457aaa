# tests for drivers/process (no kernel CAN: /bin/sh children)
add_executable(process_unit_tests child_process_test.cpp shell_quote_test.cpp)
target_link_libraries(process_unit_tests PRIVATE hil::process GTest::gtest_main)
gtest_discover_tests(process_unit_tests DISCOVERY_MODE PRE_TEST)
