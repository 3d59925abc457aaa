add_library(hil_controller_lib
  ati_force_sensor_port.cpp
  bus_probe.cpp
  bus_setup.cpp
  cell_hardware.cpp
  cia401_force_sensor_port.cpp
  control_loop.cpp
  controller_config.cpp
  controller_session.cpp
  cycle_log.cpp
  drive_feedback_check.cpp
  drive_state_check.cpp
  drive_torque_check.cpp
  elastic_law_config.cpp
  fivebar_law_config.cpp
  force_sensor_port.cpp
  pagilla_law_config.cpp
  probe_report.cpp
)
# The controller program: sees control/ and the drivers' master side, never
# plant/ (hil_library_includes).
hil_library_includes(hil_controller_lib hil/controller)
target_link_libraries(hil_controller_lib
  PUBLIC hil::control hil::ati hil::can hil::cia402 hil::cia401 hil::rt hil::cell hil::config spdlog::spdlog)

add_executable(controller main.cpp)
target_link_libraries(controller PRIVATE hil_controller_lib hil::control hil::can hil::cell CLI11::CLI11 spdlog::spdlog)
