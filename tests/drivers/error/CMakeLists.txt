# Unit tests for drivers/error: the hil::Error root and the error categories
# (hil, canopen.sdo_abort, can.send), and that every exception of the
# project derives from hil::Error.
add_executable(error_unit_tests error_test.cpp)
target_link_libraries(error_unit_tests PRIVATE hil::drivers hil::plant hil::runner can_decode_lib GTest::gtest_main)
gtest_discover_tests(error_unit_tests DISCOVERY_MODE PRE_TEST)
