# hil_cia402: CiA 402 drive profile (CST), device side (Cia402Drive) and
# master side (Cia402Master, Cia402Group), on the CiA 301 services of
# hil::canopen.
add_library(hil_cia402
  cia402_drive.cpp
  cia402_group.cpp
  cia402_master.cpp
  drive_object_dictionary.cpp
  power_state_machine.cpp
  scaling.cpp
)
hil_library_includes(hil_cia402 drivers/cia402)
target_link_libraries(hil_cia402 PUBLIC hil::canopen hil::can)
add_library(hil::cia402 ALIAS hil_cia402)
