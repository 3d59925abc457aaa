add_subdirectory(can)
add_subdirectory(canopen)
add_subdirectory(cia402)
add_subdirectory(ati)
