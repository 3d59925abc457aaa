# can-decode: decoder of the cell's CAN traffic (candump text), bus-load
# summary and generator of the cell DBC (tools/cell.dbc).

# The ATI helper's DBC fragment is merged into the cell DBC; it is compiled
# in so `can-decode --dbc` needs no source tree. Re-configures when it changes.
set(HIL_ATI_DBC_FILE ${PROJECT_SOURCE_DIR}/drivers/ati/ft_sensor.dbc)
if(EXISTS ${HIL_ATI_DBC_FILE})
  file(READ ${HIL_ATI_DBC_FILE} HIL_ATI_DBC_TEXT)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${HIL_ATI_DBC_FILE})
else()
  set(HIL_ATI_DBC_TEXT "")
  message(WARNING "drivers/ati/ft_sensor.dbc not found: can-decode's DBC will lack the sensor messages")
endif()
configure_file(ati_dbc_text.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/generated/tools/can-decode/ati_dbc_text.hpp @ONLY)

add_library(can_decode_lib STATIC
  bus_load_report.cpp
  cell_bus.cpp
  cell_dbc.cpp
  code_names.cpp
  frame_decoder.cpp
  log_decoder.cpp
)
hil_library_includes(can_decode_lib tools/can-decode)
target_include_directories(can_decode_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(can_decode_lib PUBLIC hil::ati hil::can hil::canopen hil::cia402 hil::cia401 hil_runner)

add_executable(can-decode main.cpp)
target_link_libraries(can-decode PRIVATE can_decode_lib CLI11::CLI11)
