# drive-emu: one emulated CiA 402 CST drive with an inertia + viscous load.
# The load model and its SYNC-by-SYNC coupling to the drive (header-only)
# are tested in tests/drivers/cia402.
add_library(drive_emu_load INTERFACE)
hil_library_includes(drive_emu_load tools/drive-emu)
target_link_libraries(drive_emu_load INTERFACE hil::cia402)

add_executable(drive-emu main.cpp)
target_link_libraries(drive-emu PRIVATE drive_emu_load hil::cia402 hil::canopen hil::can hil::cell CLI11::CLI11 spdlog::spdlog)
