# hil::runner: scenarios, child processes, bus recording, metrics, reports.
add_library(hil_runner
  lib/bus_load.cpp
  lib/bus_recorder.cpp
  lib/controller_loss.cpp
  lib/csv_table.cpp
  lib/json_text.cpp
  lib/log_file_tail.cpp
  lib/metrics.cpp
  lib/scenario.cpp
  runner/drive_supervision.cpp
  runner/elastic_gain_tools.cpp
  runner/elastic_gains_command.cpp
  runner/faults_command.cpp
  runner/faults_plan.cpp
  runner/faults_process_trial.cpp
  runner/faults_trial.cpp
  runner/fivebar_model_tools.cpp
  runner/figure_files.cpp
  runner/fivebar_tools_command.cpp
  runner/incomplete_run.cpp
  runner/loopback_run.cpp
  runner/paper_tables.cpp
  runner/progress_display.cpp
  runner/run_command.cpp
  runner/run_steps.cpp
  runner/cycle_timing.cpp
  runner/sweep_command.cpp
  runner/sweep_dask.cpp
  runner/sweep_local_pool.cpp
  runner/sweep_plan.cpp
  runner/sweep_progress.cpp
  runner/sweep_resume.cpp
  runner/sweep_statistics.cpp
  runner/vcan_run.cpp
)
hil_library_includes(hil_runner hil/lib hil/runner)
# The in-process run (--bus loopback) links both stacks; the programs
# build/bin/plant and build/bin/controller still link only their own.
target_link_libraries(hil_runner
  PUBLIC hil::can hil::error hil::process hil::plant hil_controller_lib tomlplusplus::tomlplusplus Threads::Threads
  PRIVATE hil::config spdlog::spdlog)
target_compile_definitions(hil_runner PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_library(hil::runner ALIAS hil_runner)

add_executable(hil runner/main.cpp)
target_link_libraries(hil PRIVATE hil::runner CLI11::CLI11)
target_compile_definitions(hil PRIVATE HIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/controller/CMakeLists.txt)
  add_subdirectory(controller)
endif()
