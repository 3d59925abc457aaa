# hil_canopen: CiA 301 services (OD, EDS, NMT, SYNC, SDO, PDO, heartbeat,
# EMCY) for both the device side and the master side, over hil::can.
# (Headers first; the sources are being added. Until then this is an
# interface target so dependants can compile against the headers.)
add_library(hil_canopen INTERFACE)
target_include_directories(hil_canopen INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hil_canopen INTERFACE hil::can)
add_library(hil::canopen ALIAS hil_canopen)
