# Unit tests of tools/can-decode (decoder, DBC generator, bus-load report).
if(TARGET can_decode_lib)
  add_executable(can_decode_tests
    bus_load_report_test.cpp
    cell_dbc_test.cpp
    frame_decoder_test.cpp
    log_decoder_test.cpp
  )
  target_link_libraries(can_decode_tests PRIVATE can_decode_lib GTest::gtest_main)
  target_compile_definitions(can_decode_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(can_decode_tests DISCOVERY_MODE PRE_TEST)
endif()
