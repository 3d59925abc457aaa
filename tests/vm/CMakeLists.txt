# Tests of the vcan test environment itself (tools/vcan-up, tools/vcan-vm):
# they need real kernel SocketCAN, hence the `vcan` label. tools/test runs
# them natively where vcan exists, else inside tools/vcan-vm.
find_program(HIL_SH sh REQUIRED)
add_test(NAME vm.vcan_smoke.cansend_frame_reaches_candump
         COMMAND ${HIL_SH} ${CMAKE_CURRENT_SOURCE_DIR}/vcan_smoke_test.sh vcan0)
set_tests_properties(vm.vcan_smoke.cansend_frame_reaches_candump PROPERTIES
  LABELS vcan TIMEOUT 120)
