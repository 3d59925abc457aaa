# tests for drivers/ati
add_executable(ati_unit_tests
  protocol_test.cpp
  status_word_test.cpp
  id_collision_test.cpp
  gauge_model_test.cpp
  ft_sensor_device_test.cpp
  ft_sensor_master_test.cpp
)
target_link_libraries(ati_unit_tests PRIVATE hil::ati GTest::gtest_main)
gtest_discover_tests(ati_unit_tests DISCOVERY_MODE PRE_TEST)
