# hil_cia401: CiA 401 generic I/O profile, analogue inputs only: the
# emulated 3-channel analogue input module (device side) and its master
# (bring-up over SDO, cyclic TPDO1, counts -> N), on hil::canopen.
add_library(hil_cia401
  adc_model.cpp
  analog_input_master.cpp
  analog_input_module.cpp
  analog_input_od.cpp
)
hil_library_includes(hil_cia401 drivers/cia401)
target_link_libraries(hil_cia401 PUBLIC hil::canopen hil::can hil::error)
add_library(hil::cia401 ALIAS hil_cia401)
