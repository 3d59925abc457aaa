# hil_rt: primitives for the cyclic loops (header-only).
add_library(hil_rt INTERFACE)
hil_library_includes(hil_rt drivers/rt)
target_link_libraries(hil_rt INTERFACE hil::error Threads::Threads)
add_library(hil::rt ALIAS hil_rt)
