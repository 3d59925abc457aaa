# hil::drivers is the union of the bus layer and the protocol stacks on it.
add_subdirectory(can)

add_library(hil_drivers INTERFACE)
target_link_libraries(hil_drivers INTERFACE hil_can)
add_library(hil::drivers ALIAS hil_drivers)
