add_library(hil_controller_lib controller_config.cpp cycle_log.cpp bus_setup.cpp control_loop.cpp)
# The controller program: sees control/ and the drivers' master side, never
# plant/ (hil_library_includes).
hil_library_includes(hil_controller_lib hil/controller)
target_link_libraries(hil_controller_lib
  PUBLIC hil::control hil::ati hil::can hil::cia402 hil::rt
  PRIVATE hil::config spdlog::spdlog)

add_executable(controller main.cpp)
target_link_libraries(controller PRIVATE hil_controller_lib hil::control hil::can CLI11::CLI11 spdlog::spdlog)
