# hil::drivers is the union of the bus layer and the protocol stacks on it.
add_subdirectory(error)    # hil::Error, the project's one exception root, and its categories
add_subdirectory(can)      # CanBus, SocketCAN, loopback, candump text form
add_subdirectory(canopen)  # CiA 301 services: OD, NMT, SYNC, SDO, PDO, heartbeat, EMCY
add_subdirectory(cia402)   # CiA 402 drive profile (CST), device and master side
add_subdirectory(cia401)   # CiA 401 analogue input module, device and master side
add_subdirectory(ati)      # ATI Net CAN OEM F/T sensor protocol, device and master side
add_subdirectory(rt)       # hand-off from the cyclic loops to writer threads
add_subdirectory(config)   # strict TOML scenario reading (hil::config; not part of hil::drivers)
add_subdirectory(cell)     # a cell's devices as data, shared by plant and controller (hil::cell)
add_subdirectory(process)  # child programs and shell quoting (runner, vcan tests)

add_library(hil_drivers INTERFACE)
foreach(module error can canopen cia402 cia401 ati rt process)
  if(TARGET hil_${module})
    target_link_libraries(hil_drivers INTERFACE hil_${module})
  endif()
endforeach()
add_library(hil::drivers ALIAS hil_drivers)
