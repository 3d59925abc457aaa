# drive-emu: one emulated CiA 402 CST drive with an inertia + viscous load.
# The load model (header-only) is tested in tests/drivers/cia402.
add_library(drive_emu_load INTERFACE)
hil_library_includes(drive_emu_load tools/drive-emu)

add_executable(drive-emu main.cpp)
target_link_libraries(drive-emu PRIVATE drive_emu_load hil::cia402 hil::canopen hil::can CLI11::CLI11 spdlog::spdlog)
