# drive-emu: one emulated CiA 402 CST drive with an inertia + viscous load.
add_executable(drive-emu main.cpp)
target_include_directories(drive-emu PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(drive-emu PRIVATE hil::cia402 hil::can CLI11::CLI11 spdlog::spdlog)
