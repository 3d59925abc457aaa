# tests for drivers/ati
add_executable(ati_unit_tests
  protocol_test.cpp
  status_word_test.cpp
  gauge_model_test.cpp
  ft_sensor_device_test.cpp
  ft_sensor_master_test.cpp
)
target_link_libraries(ati_unit_tests PRIVATE hil::ati GTest::gtest_main)
gtest_discover_tests(ati_unit_tests DISCOVERY_MODE PRE_TEST)

# ft-emu's script reader (tools/ft-emu) is tested here too.
if(TARGET ft_emu_script)
  add_executable(ft_emu_script_tests wrench_script_test.cpp)
  target_link_libraries(ft_emu_script_tests PRIVATE ft_emu_script GTest::gtest_main)
  gtest_discover_tests(ft_emu_script_tests DISCOVERY_MODE PRE_TEST)
endif()

# Integration over kernel SocketCAN: the master against an ft-emu process.
if(TARGET ft-emu)
  add_executable(ft_emu_vcan_tests ft_emu_vcan_test.cpp)
  target_link_libraries(ft_emu_vcan_tests PRIVATE hil::ati hil::can hil::process GTest::gtest_main)
  target_compile_definitions(ft_emu_vcan_tests PRIVATE FT_EMU_PATH="$<TARGET_FILE:ft-emu>")
  add_dependencies(ft_emu_vcan_tests ft-emu)
  gtest_discover_tests(ft_emu_vcan_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS vcan)
endif()
