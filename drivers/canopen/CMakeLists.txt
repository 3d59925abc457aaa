# hil_canopen: CiA 301 services (OD, EDS, NMT, SYNC, SDO, PDO, heartbeat,
# EMCY) for both the device side and the master side, over hil::can.
add_library(hil_canopen
  common.cpp
  communication_objects.cpp
  eds.cpp
  emcy.cpp
  frame_router.cpp
  heartbeat.cpp
  local_node.cpp
  nmt.cpp
  object_dictionary.cpp
  pdo.cpp
  pdo_config.cpp
  pdo_mapping.cpp
  realtime_driver.cpp
  sdo_abort.cpp
  sdo_client.cpp
  sdo_server.cpp
  sync.cpp
)
hil_library_includes(hil_canopen drivers/canopen)
target_link_libraries(hil_canopen PUBLIC hil::can)
add_library(hil::canopen ALIAS hil_canopen)
