add_executable(rt_unit_tests background_writer_test.cpp csv_row_test.cpp)
target_link_libraries(rt_unit_tests PRIVATE hil::rt GTest::gtest_main)
gtest_discover_tests(rt_unit_tests DISCOVERY_MODE PRE_TEST)
