# The paper's gait NLP on the framework: gait_problem.cpp lists the pieces, one file per
# constraint group in constraints/ (named by the paper's equation), the objective in costs/.
add_library(cosmos_opt_formulation STATIC
  gait_problem.cpp variables.cpp initial_guess.cpp
  constraints/defects_eq26.cpp
  constraints/dynamics_eq2.cpp
  constraints/stance_eq3_eq4.cpp
  constraints/stance_wrench.cpp
  constraints/impact_map_A1_A2.cpp
  constraints/impact_friction_eq12.cpp
  constraints/touchdown_eq11.cpp
  constraints/position_continuity_eq15.cpp
  constraints/start_of_motion.cpp
  constraints/swing_and_torso_path_eq6_eq8.cpp
  constraints/foot_placement.cpp
  constraints/stability_criterion_eq19.cpp
  constraints/mean_speed_eq10.cpp
  constraints/periodicity.cpp
  costs/energy_objective_eq27.cpp
  costs/speed_objective.cpp
  costs/regularizer.cpp)
target_include_directories(cosmos_opt_formulation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmos_opt_formulation PUBLIC cosmos_opt_nlp)
target_compile_options(cosmos_opt_formulation PRIVATE -Wall -Wextra)
