# hil::cell: a cell's devices as data (drives, force sensor, node IDs), each
# robot's default list, and the one reader of [devices] that the plant and
# the controller share.
add_library(hil_cell
  can_id_layout.cpp
  cell_bus.cpp
  device_list.cpp
  device_list_reader.cpp
  robot_devices.cpp
)
hil_library_includes(hil_cell drivers/cell)
target_link_libraries(hil_cell PUBLIC hil::error hil::config hil::can tomlplusplus::tomlplusplus PRIVATE hil::ati)
add_library(hil::cell ALIAS hil_cell)
