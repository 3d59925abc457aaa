# tests for drivers/cell
add_executable(cell_unit_tests
  can_id_layout_test.cpp
  cell_bus_test.cpp
  device_list_test.cpp
)
target_link_libraries(cell_unit_tests PRIVATE hil::cell tomlplusplus::tomlplusplus GTest::gtest_main)
gtest_discover_tests(cell_unit_tests DISCOVERY_MODE PRE_TEST)
