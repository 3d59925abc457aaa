# tests for drivers/cia401
add_executable(cia401_unit_tests
  adc_model_test.cpp
  analog_input_eds_test.cpp
  analog_input_master_test.cpp
  analog_input_module_test.cpp
)
hil_library_includes(cia401_unit_tests tests/drivers/cia401)
target_link_libraries(cia401_unit_tests PRIVATE hil::cia401 hil::canopen hil::can GTest::gtest_main Threads::Threads)
target_compile_definitions(cia401_unit_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(cia401_unit_tests DISCOVERY_MODE PRE_TEST)

# Prints the module's EDS (regenerates drivers/cia401/analog_input.eds).
add_executable(cia401_print_eds print_analog_input_eds.cpp)
target_link_libraries(cia401_print_eds PRIVATE hil::cia401)
