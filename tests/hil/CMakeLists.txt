add_executable(hil_unit_tests bus_load_test.cpp metrics_test.cpp scenario_test.cpp)
target_link_libraries(hil_unit_tests PRIVATE hil::runner GTest::gtest_main)
gtest_discover_tests(hil_unit_tests DISCOVERY_MODE PRE_TEST)
