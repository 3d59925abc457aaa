# Unit tests for drivers/canopen, all on the in-process loopback bus.
add_executable(canopen_unit_tests
  eds_test.cpp
  nmt_heartbeat_test.cpp
  object_dictionary_test.cpp
  pdo_fd_test.cpp
  pdo_mapping_test.cpp
  pdo_test.cpp
  sdo_test.cpp
  send_counters_test.cpp
  sync_emcy_test.cpp
)
target_link_libraries(canopen_unit_tests PRIVATE hil::canopen GTest::gtest_main Threads::Threads)
gtest_discover_tests(canopen_unit_tests DISCOVERY_MODE PRE_TEST)

# Cyclic-path cost (not a test): build/bin/bench_canopen
add_executable(bench_canopen bench_canopen.cpp)
target_link_libraries(bench_canopen PRIVATE hil::canopen benchmark::benchmark Threads::Threads)
