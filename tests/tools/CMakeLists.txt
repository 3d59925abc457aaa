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

# tools/install-deps with a fake dpkg-query / apt-get on PATH (no root, no
# network): quiet when everything is there, installs exactly what is missing.
find_program(HIL_SH sh REQUIRED)
add_test(NAME tools.install_deps.installs_only_missing_packages
         COMMAND ${HIL_SH} ${CMAKE_CURRENT_SOURCE_DIR}/install_deps_test.sh ${PROJECT_SOURCE_DIR}/tools/install-deps)
set_tests_properties(tools.install_deps.installs_only_missing_packages PROPERTIES TIMEOUT 60)
