# ft-emu: one emulated ATI Net CAN OEM F/T board on a CAN bus.
add_library(ft_emu_script STATIC wrench_script.cpp)
hil_library_includes(ft_emu_script tools/ft-emu)
target_link_libraries(ft_emu_script PUBLIC hil::ati)

add_executable(ft-emu main.cpp)
target_link_libraries(ft-emu PRIVATE ft_emu_script hil::ati hil::can hil::cell CLI11::CLI11 spdlog::spdlog)
