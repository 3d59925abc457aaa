# hil_ati: ATI Net CAN OEM F/T sensor protocol, device (emulator) and master side.
add_library(hil_ati
  protocol.cpp
  status_word.cpp
  gauge_model.cpp
  ft_sensor_device.cpp
  ft_sensor_master.cpp
)
hil_library_includes(hil_ati drivers/ati)
target_link_libraries(hil_ati PUBLIC hil::can Eigen3::Eigen PRIVATE spdlog::spdlog)
add_library(hil::ati ALIAS hil_ati)
