add_library(hil_controller_lib controller_config.cpp cycle_log.cpp bus_setup.cpp control_loop.cpp controller_session.cpp)
target_include_directories(hil_controller_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_controller_lib PUBLIC hil::control hil::drivers tomlplusplus::tomlplusplus PRIVATE spdlog::spdlog)

add_executable(controller main.cpp)
target_link_libraries(controller PRIVATE hil_controller_lib hil::drivers CLI11::CLI11 spdlog::spdlog)
