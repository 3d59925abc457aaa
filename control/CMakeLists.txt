# hil::control — pure control math (Pagilla & Yu 2001; Uddin & Nasu five-bar; Barasuol et al. elastic joints): kinematics, dynamics,
# constraint, trajectory, laws, supervisor, controller. No I/O, no clocks;
# links Eigen only (nothing of ours).
add_library(hil_control
  adaptive_free_motion_law.cpp
  arm2link_dynamics.cpp
  arm2link_kinematics.cpp
  blend_trajectory.cpp
  fivebar_dynamics.cpp
  fivebar_kinematics.cpp
  fivebar_law.cpp
  constrained_motion_law.cpp
  elastic_arm_model.cpp
  elastic_gain_preconditions.cpp
  elastic_impedance_law.cpp
  pagilla_law.cpp
  smooth_trajectory.cpp
  gain_checks.cpp
  phase_supervisor.cpp
  straight_constraint.cpp
  surface_finishing_controller.cpp
  task_trajectory.cpp
  transition_law.cpp
)
hil_library_includes(hil_control control)
target_link_libraries(hil_control PUBLIC Eigen3::Eigen)
target_compile_features(hil_control PUBLIC cxx_std_20)
add_library(hil::control ALIAS hil_control)
