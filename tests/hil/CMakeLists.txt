add_executable(hil_unit_tests bus_load_test.cpp metrics_test.cpp scenario_test.cpp
                              run_steps_test.cpp sweep_plan_test.cpp pagilla_metrics_test.cpp
                              paper_tables_test.cpp controller_loss_test.cpp log_file_tail_test.cpp
                              drive_supervision_test.cpp incomplete_run_test.cpp
                              json_text_test.cpp sweep_progress_test.cpp sweep_resume_test.cpp
                              sweep_statistics_test.cpp cycle_timing_test.cpp
                              bus_recorder_test.cpp)
target_link_libraries(hil_unit_tests PRIVATE hil::runner GTest::gtest_main)
target_compile_definitions(hil_unit_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(hil_unit_tests DISCOVERY_MODE PRE_TEST)

# `hil run --bus loopback` end to end in this process: no kernel CAN.
add_executable(loopback_run_tests loopback_run_test.cpp)
target_link_libraries(loopback_run_tests PRIVATE hil::runner hil::can GTest::gtest_main)
target_compile_definitions(loopback_run_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(loopback_run_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

add_executable(controller_config_tests controller_config_test.cpp cycle_log_test.cpp cell_hardware_test.cpp
                                       controller_session_test.cpp fivebar_controller_config_test.cpp
                                       cia401_force_sensor_port_test.cpp elastic_controller_config_test.cpp
                                       bus_setup_test.cpp pagilla_law_config_test.cpp
                                       drive_feedback_check_test.cpp drive_state_check_test.cpp
                                       drive_torque_check_test.cpp)
target_link_libraries(controller_config_tests PRIVATE hil_controller_lib GTest::gtest_main spdlog::spdlog)
target_compile_definitions(controller_config_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(controller_config_tests DISCOVERY_MODE PRE_TEST)

# controller --probe's library against the emulated devices on the in-process bus.
add_executable(bus_probe_tests bus_probe_test.cpp)
target_link_libraries(bus_probe_tests PRIVATE hil_controller_lib hil::cia402 hil::cia401 hil::ati GTest::gtest_main)
gtest_discover_tests(bus_probe_tests DISCOVERY_MODE PRE_TEST)

# hil faults: the fault draws and judgements, a bus-off trial in process;
# the process kinds' draws, refusals and verdict rules.
add_executable(faults_tests faults_test.cpp faults_process_test.cpp)
target_link_libraries(faults_tests PRIVATE hil::runner hil::can GTest::gtest_main)
target_compile_definitions(faults_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(faults_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

add_executable(corrupt_pdo_tests corrupt_pdo_test.cpp)
target_link_libraries(corrupt_pdo_tests PRIVATE hil::runner hil::can GTest::gtest_main)
target_compile_definitions(corrupt_pdo_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(corrupt_pdo_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

# The short fault-injection campaign CI runs (docs/safety.md): 2 trials of
# every in-process kind; fails when a trial is UNSAFE (exit 1).
add_test(NAME FaultsCampaign.ShortInProcessCampaignIsSafe
         COMMAND hil faults ${PROJECT_SOURCE_DIR}/tests/hil/short_following.toml --trials 2 --seed 14 --force-limit-n 135
                 --out ${CMAKE_BINARY_DIR}/faults_short_campaign)
set_tests_properties(FaultsCampaign.ShortInProcessCampaignIsSafe PROPERTIES TIMEOUT 900)

# The process kinds over vcan, in the VM (CI's vcan stage): 1 trial each of
# controller_kill, controller_stop and plant_kill (plant and controller as
# processes); fails when a trial is UNSAFE or every trial of a kind is void.
# Lockstep: realtime at 4 ms does not hold in a loaded TCG VM (docs/safety.md,
# "The process kinds"). No force limit: it asserts the drives' and the
# controller's stops; forces are in docs/results/faults_process.md.
add_test(NAME FaultsCampaign.ProcessKindsOverVcanAreSafe
         COMMAND hil faults ${PROJECT_SOURCE_DIR}/tests/hil/process_faults.toml --bus vcan --can vcan0 --pacing lockstep --trials 1
                 --seed 14 --out ${CMAKE_BINARY_DIR}/faults_process_campaign)
set_tests_properties(FaultsCampaign.ProcessKindsOverVcanAreSafe PROPERTIES LABELS vcan TIMEOUT 600)

# Ctrl-C and SIGTERM mid-run: `hil run --bus loopback` as a process, signalled.
add_executable(interrupted_run_tests interrupted_run_test.cpp)
target_link_libraries(interrupted_run_tests PRIVATE hil::process GTest::gtest_main)
target_compile_definitions(interrupted_run_tests PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                         HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(interrupted_run_tests hil)
gtest_discover_tests(interrupted_run_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

# End to end over vcan: needs the hil, plant and controller programs.
add_executable(hil_vcan_tests hil_vcan_test.cpp)
target_link_libraries(hil_vcan_tests PRIVATE hil::process GTest::gtest_main)
target_compile_definitions(hil_vcan_tests PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                  HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(hil_vcan_tests hil controller)
if(TARGET plant)
  add_dependencies(hil_vcan_tests plant)
endif()
gtest_discover_tests(hil_vcan_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS vcan TIMEOUT 900)

# The controller killed mid-run over vcan (the drives' own reaction), Ctrl-C over vcan.
add_executable(controller_loss_vcan_tests controller_loss_vcan_test.cpp)
target_link_libraries(controller_loss_vcan_tests PRIVATE hil::process GTest::gtest_main)
target_compile_definitions(controller_loss_vcan_tests PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                              HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(controller_loss_vcan_tests hil controller)
if(TARGET plant)
  add_dependencies(controller_loss_vcan_tests plant)
endif()
gtest_discover_tests(controller_loss_vcan_tests DISCOVERY_MODE PRE_TEST PROPERTIES LABELS vcan TIMEOUT 900)

# How many times faster than real time a lockstep run goes: in process over
# the loopback bus (anywhere) and `hil run` over vcan0 (in the VM).
add_executable(bench_lockstep_run bench_lockstep_run.cpp)
target_link_libraries(bench_lockstep_run PRIVATE hil_controller_lib hil::plant hil::process benchmark::benchmark Threads::Threads)
target_compile_definitions(bench_lockstep_run PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                      HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The controller's cycle (ControlLoop) against the plant over the in-process
# loopback bus: no kernel CAN.
add_executable(control_loop_tests control_loop_test.cpp control_loop_law_stop_test.cpp)
target_link_libraries(control_loop_tests PRIVATE hil_controller_lib hil::plant GTest::gtest_main spdlog::spdlog)
target_compile_definitions(control_loop_tests PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(control_loop_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300)

# The five-bar's model figures (hil lift-band, hil workspace): no bus.
add_executable(fivebar_tools_tests fivebar_model_tools_test.cpp)
target_link_libraries(fivebar_tools_tests PRIVATE hil::runner hil::process GTest::gtest_main)
target_compile_definitions(fivebar_tools_tests PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                       HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fivebar_tools_tests hil)
gtest_discover_tests(fivebar_tools_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# The elastic-joint cell's gain preconditions (hil gains, hil run's check): no bus.
add_executable(elastic_gains_tests elastic_gain_tools_test.cpp)
target_link_libraries(elastic_gains_tests PRIVATE hil::runner hil::process GTest::gtest_main)
target_compile_definitions(elastic_gains_tests PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                       HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(elastic_gains_tests hil)
gtest_discover_tests(elastic_gains_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# A colliding CAN ID layout through the programs (hil run, controller,
# plant, ft-emu, drive-emu): refused before anything is sent. No kernel CAN.
add_executable(can_id_layout_cli_tests can_id_layout_cli_test.cpp)
target_link_libraries(can_id_layout_cli_tests PRIVATE hil::process GTest::gtest_main)
target_compile_definitions(can_id_layout_cli_tests PRIVATE HIL_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
                                                           HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(can_id_layout_cli_tests hil controller ft-emu drive-emu)
if(TARGET plant)
  add_dependencies(can_id_layout_cli_tests plant)
  target_compile_definitions(can_id_layout_cli_tests PRIVATE HIL_HAVE_PLANT=1)
endif()
gtest_discover_tests(can_id_layout_cli_tests DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 120)

# `hil sweep` end to end over the loopback bus: a refused cell never shows
# the figures of an earlier sweep's summary.json in its folder.
find_program(HIL_TEST_SH sh REQUIRED)
add_test(NAME HilSweep.AFailedCellShowsNoStaleSummary
         COMMAND ${HIL_TEST_SH} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_stale_summary_test.sh $<TARGET_FILE:hil> ${PROJECT_SOURCE_DIR})
set_tests_properties(HilSweep.AFailedCellShowsNoStaleSummary PROPERTIES TIMEOUT 300)

# `hil sweep --scheduler` on a real localhost Dask cluster (a scheduler and
# two workers on random free ports, stopped whatever happens): the same
# results and bit-identical lockstep cells as the local pool, resume, SIGINT.
add_test(NAME HilSweep.DaskClusterMatchesTheLocalPool
         COMMAND ${HIL_TEST_SH} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_dask_test.sh $<TARGET_FILE:hil> ${PROJECT_SOURCE_DIR})
set_tests_properties(HilSweep.DaskClusterMatchesTheLocalPool PROPERTIES TIMEOUT 300)
