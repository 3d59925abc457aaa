cmake_minimum_required(VERSION 3.25)
project(surface_finishing_hil VERSION 0.1 LANGUAGES CXX)

# C++20, warnings on, every program in build/bin.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_compile_options(-Wall -Wextra -Wpedantic)

# Every dependency comes from a Debian package (tools/install-deps); nothing
# is downloaded at build time.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(benchmark REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(Threads REQUIRED)

enable_testing()
include(GoogleTest)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(HilLibraryIncludes)  # hil_library_includes(): each target sees only what it links

add_subdirectory(control)   # pure math, links nothing of ours
add_subdirectory(drivers)   # CAN bus, CANopen, CiA 402, ATI F/T protocol, config files
add_subdirectory(plant)     # ODE cell behind emulated devices (-> drivers)
add_subdirectory(hil)       # controller program, runner, metrics (-> all)
add_subdirectory(tools)     # user programs (decoder, emulators)
add_subdirectory(tests)     # GoogleTest unit + vcan integration tests, benchmarks
