# Unit tests of tools/can-decode (decoder, DBC generator, bus-load report).
if(TARGET can_decode_lib)
  add_executable(can_decode_tests
    bus_load_report_test.cpp
    cell_dbc_test.cpp
    frame_decoder_test.cpp
    log_decoder_test.cpp
  )
  target_link_libraries(can_decode_tests PRIVATE can_decode_lib hil::cell GTest::gtest_main)
  target_compile_definitions(can_decode_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(can_decode_tests DISCOVERY_MODE PRE_TEST)
endif()

# tools/install-deps with a fake dpkg-query / apt-get on PATH (no root, no
# network): quiet when everything is there, installs exactly what is missing.
find_program(HIL_SH sh REQUIRED)
add_test(NAME tools.install_deps.installs_only_missing_packages
         COMMAND ${HIL_SH} ${CMAKE_CURRENT_SOURCE_DIR}/install_deps_test.sh ${PROJECT_SOURCE_DIR}/tools/install-deps)
set_tests_properties(tools.install_deps.installs_only_missing_packages PROPERTIES TIMEOUT 60)

# tools/report.py on a real short elastic-joint run (`hil run --bus loopback`,
# /usr/bin/python3 with matplotlib, as tools/install-deps installs it): every
# plot of the cell is drawn and listed in index.html; --strict fails when one
# lost its data.
if(TARGET hil)
  add_test(NAME tools.report.elastic_run_draws_every_plot
           COMMAND ${HIL_SH} ${CMAKE_CURRENT_SOURCE_DIR}/report_elastic_test.sh $<TARGET_FILE:hil> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools.report.elastic_run_draws_every_plot PROPERTIES TIMEOUT 600)
endif()

# A run's and a sweep's index.html in headless Chromium (Debian's chromium,
# tools/install-deps): no missing image, no broken link, no console message,
# no quoted string or raw JSON in a table cell.
if(TARGET hil)
  add_test(NAME tools.report.pages_render_in_chromium
           COMMAND ${HIL_SH} ${CMAKE_CURRENT_SOURCE_DIR}/report_html_test.sh $<TARGET_FILE:hil> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools.report.pages_render_in_chromium PROPERTIES TIMEOUT 300)
endif()

# tools/report_html.py's summary rows, units and paper values (no browser).
add_test(NAME tools.report.html_summary_units_and_paper_values
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_html_unit_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.report.html_summary_units_and_paper_values PROPERTIES TIMEOUT 60)

# tools/perf_runs.py in its quick mode: one `hil run` of
# tests/hil/short_following.toml under /usr/bin/time -v (Debian `time`,
# tools/install-deps); the table has its columns and figures, a missing
# benchmark program is said to be not there, bad input fails clearly.
if(TARGET hil)
  add_test(NAME tools.perf_runs.quick_run_writes_the_table
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/perf_runs_test.py $<TARGET_FILE:hil> ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools.perf_runs.quick_run_writes_the_table PROPERTIES TIMEOUT 120)
endif()

# tools/cycle_split.py briefly on the in-process bus: its table's columns,
# each row's ratios its own columns' quotients, earlier rows kept, --bus vcan
# without vcan0 failing with the benchmark's message.
if(TARGET hil AND TARGET bench_socketcan)
  add_test(NAME tools.cycle_split.loopback_rows_and_ratios
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cycle_split_test.py ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools.cycle_split.loopback_rows_and_ratios PROPERTIES TIMEOUT 240)
endif()
