# Unit tests of hil::control against an in-test rigid model (rigid_arm_sim.hpp):
# no CAN, no ODE.
add_library(control_test_support INTERFACE)  # tests/control/rigid_arm_sim.hpp, fivebar_sim.hpp, elastic_arm_sim.hpp
hil_library_includes(control_test_support tests/control)
target_link_libraries(control_test_support INTERFACE hil::control Eigen3::Eigen)

add_executable(control_unit_tests
  adaptive_free_motion_law_test.cpp
  arm2link_dynamics_test.cpp
  arm2link_kinematics_test.cpp
  blend_trajectory_test.cpp
  fivebar_dynamics_test.cpp
  fivebar_kinematics_test.cpp
  fivebar_law_test.cpp
  constrained_motion_law_test.cpp
  elastic_arm_model_test.cpp
  elastic_gain_preconditions_test.cpp
  elastic_impedance_law_test.cpp
  pagilla_law_test.cpp
  phase_supervisor_test.cpp
  smooth_trajectory_test.cpp
  straight_constraint_test.cpp
  surface_finishing_controller_test.cpp
  task_trajectory_test.cpp
  transition_law_test.cpp
)
target_link_libraries(control_unit_tests PRIVATE hil::control control_test_support GTest::gtest_main)
gtest_discover_tests(control_unit_tests DISCOVERY_MODE PRE_TEST)

# One control cycle (laws + supervisor): build/bin/bench_control_cycle.
add_executable(bench_control_cycle bench_control_cycle.cpp)
target_link_libraries(bench_control_cycle PRIVATE hil::control benchmark::benchmark)
