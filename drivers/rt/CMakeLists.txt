# hil_rt: primitives for the cyclic loops (header-only).
add_library(hil_rt INTERFACE)
target_include_directories(hil_rt INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_rt INTERFACE hil::error Threads::Threads)
add_library(hil::rt ALIAS hil_rt)
