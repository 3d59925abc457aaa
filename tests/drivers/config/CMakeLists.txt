# tests for drivers/config (hil::config: strict TOML sections, loader)
add_executable(config_unit_tests toml_section_test.cpp toml_file_test.cpp)
target_link_libraries(config_unit_tests PRIVATE hil::config GTest::gtest_main)
gtest_discover_tests(config_unit_tests DISCOVERY_MODE PRE_TEST)
