# Include hygiene (cmake/HilLibraryIncludes.cmake): a target sees only the
# headers of the libraries it links. Each probe is a one-include source
# compiled in an object library (not built by default) that links one real
# library of ours; the CTest test builds it with the project's own build:
#   - wrong way: the include must fail with "No such file" for that header
#     (any other failure, or a successful compile, fails the test);
#   - right way: the same probe must compile where the owner is linked, so
#     the wrong-way tests fail for the reason they claim.
# The tests run the build tool on this build tree, so they hold one lock.

# hil_include_probe(<name> <probe> <linked library> PASS|FAIL <header>)
function(hil_include_probe name probe library expect header)
  add_library(include_probe_${name} OBJECT EXCLUDE_FROM_ALL probe_${probe}.cpp)
  target_link_libraries(include_probe_${name} PRIVATE ${library})
  set(test include_hygiene.${name})
  add_test(NAME ${test}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target include_probe_${name})
  set_tests_properties(${test} PROPERTIES RESOURCE_LOCK hil_build_tree TIMEOUT 300 LABELS include_hygiene)
  if(expect STREQUAL "FAIL")
    string(REPLACE "." "\\." header_re ${header})
    # GCC: "fatal error: X: No such file or directory"; Clang: "'X' file not found".
    set_tests_properties(${test} PROPERTIES
      PASS_REGULAR_EXPRESSION "${header_re}: No such file or directory|'${header_re}' file not found")
  endif()
endfunction()

# The plant is the drivers' device side: never the control laws, never hil/.
hil_include_probe(plant_sees_no_control control_types hil::plant FAIL control/types.hpp)
hil_include_probe(plant_sees_no_controller hil_controller hil::plant FAIL hil/controller/controller_config.hpp)
# The controller program: control/ and the drivers, never the plant.
hil_include_probe(controller_sees_no_plant plant_config hil_controller_lib FAIL plant/plant_config.hpp)
# control/ links nothing of ours.
hil_include_probe(control_sees_no_drivers drivers_can hil::control FAIL drivers/can/can_frame.hpp)
# The lowest layer sees neither the plant nor the control laws.
hil_include_probe(drivers_see_no_plant plant_config hil::drivers FAIL plant/plant_config.hpp)
hil_include_probe(drivers_see_no_control control_types hil::drivers FAIL control/types.hpp)
# The cell's device list (drivers/cell) is below both programs: it sees
# neither the plant nor the controller.
hil_include_probe(cell_sees_no_plant plant_config hil::cell FAIL plant/plant_config.hpp)
hil_include_probe(cell_sees_no_controller hil_controller hil::cell FAIL hil/controller/controller_config.hpp)
# The runner (hil/lib, hil/runner) runs both stacks in process (hil run
# --bus loopback): it sees the plant and the controller, as hil/ may.
hil_include_probe(runner_sees_plant plant_config hil::runner PASS plant/plant_config.hpp)

# Right way: the owners' headers compile where the owner is linked.
hil_include_probe(control_sees_control control_types hil::control PASS control/types.hpp)
hil_include_probe(controller_sees_control control_types hil_controller_lib PASS control/types.hpp)
hil_include_probe(controller_sees_controller hil_controller hil_controller_lib PASS hil/controller/controller_config.hpp)
hil_include_probe(plant_sees_plant plant_config hil::plant PASS plant/plant_config.hpp)
hil_include_probe(plant_sees_drivers drivers_can hil::plant PASS drivers/can/can_frame.hpp)
