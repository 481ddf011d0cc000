# offline_opt NLP tests: LGL and Hermite-Simpson, config errors, NLP/Ipopt scaffold, exact derivatives
# (Ipopt's derivative checker), a reduced-size gait solve, and the CLI's bad input.
add_executable(test_offline_opt
  test_lgl.cpp test_transcription.cpp test_config.cpp test_nlp_ipopt.cpp test_gait_derivatives.cpp
  test_library_criterion.cpp)
target_link_libraries(test_offline_opt PRIVATE cosmos_opt_app GTest::gtest_main)
target_compile_definitions(test_offline_opt PRIVATE
  COSMOS_SRC="${COSMOS_SOURCE_DIR}" COSMOS_OPT_MODEL="${COSMOS_MODEL_DIR}/cosmos_opt.xml")
include(GoogleTest)
gtest_discover_tests(test_offline_opt DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Exact Hessian (eval_h). Own binary for a longer timeout: Ipopt's second-order checker
# asks for the Hessian once per (variable, constraint) pair, ~1 min CPU even on 1 step.
add_executable(test_offline_opt_hessian test_gait_hessian.cpp)
target_link_libraries(test_offline_opt_hessian PRIVATE cosmos_opt_app GTest::gtest_main)
target_compile_definitions(test_offline_opt_hessian PRIVATE COSMOS_OPT_MODEL="${COSMOS_MODEL_DIR}/cosmos_opt.xml")
gtest_discover_tests(test_offline_opt_hessian DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Fig. 6's ablation claim (a) vs (b) on a small problem (3 steps x 5 nodes), own binary for
# its timeout.
add_executable(test_offline_opt_ablation test_ablation_small.cpp)
target_link_libraries(test_offline_opt_ablation PRIVATE cosmos_opt_app GTest::gtest_main)
target_compile_definitions(test_offline_opt_ablation PRIVATE
  COSMOS_OPT_MODEL="${COSMOS_MODEL_DIR}/cosmos_opt.xml" COSMOS_SIM_MODEL="${COSMOS_MODEL_DIR}/cosmos.xml")
gtest_discover_tests(test_offline_opt_ablation DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# energy_form "rate": a small cold solve converges with the energy term the larger part of
# the objective (tests/offline_opt/test_energy_form.cpp); own binary for its timeout.
add_executable(test_offline_opt_energy_form test_energy_form.cpp)
target_link_libraries(test_offline_opt_energy_form PRIVATE cosmos_opt_app GTest::gtest_main)
target_compile_definitions(test_offline_opt_energy_form PRIVATE COSMOS_OPT_MODEL="${COSMOS_MODEL_DIR}/cosmos_opt.xml")
gtest_discover_tests(test_offline_opt_energy_form DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# The command line: --help and -h print the usage and exit 0.
foreach(flag --help -h)
  add_test(NAME offline_opt_cli_help${flag} COMMAND offline_opt ${flag})
  set_tests_properties(offline_opt_cli_help${flag} PROPERTIES PASS_REGULAR_EXPRESSION "usage: offline_opt")
endforeach()

# The command line: bad input gives one line on stderr and exit code 2.
set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/bad_configs)
foreach(case unknown_key inverted_bounds speed_out_of_range missing_model negative_step_time even_nodes
             bad_ipopt_option negative_regularizer_weight negative_hip_yaw_max negative_yaw_moment_max mirror_steps_two_steps nodes_per_step_wraps
             nodes_per_step_negative_wraps max_iter_wraps model_path_too_long)
  add_test(NAME offline_opt_cli_rejects_${case}
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt> -DCFG=${_bad}/${case}.json
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit2.cmake)
endforeach()
add_test(NAME offline_opt_cli_rejects_missing_file
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt> -DCFG=${_bad}/no_such_file.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_nofile -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit2.cmake)

# A reduced-size solve through the real program: one step in place, 5 nodes, exported
# through the gait-library writer into the build tree.
configure_file(small_step.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_step.json @ONLY)
file(REMOVE ${CMAKE_CURRENT_BINARY_DIR}/small_gaitlib.h)
add_test(NAME offline_opt_cli_solves_small_step
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt>
          -DCFG=${CMAKE_CURRENT_BINARY_DIR}/small_step.json
          -DHEADER=${CMAKE_CURRENT_BINARY_DIR}/small_gaitlib.h
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_small -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_solved.cmake)
set_tests_properties(offline_opt_cli_solves_small_step PROPERTIES TIMEOUT 600)

# The stance yaw-moment bound (yaw_moment_max_m) holds in a solve of the same step, whose
# free optimum needs 0.018 f_n (measured 2026-12-21); two solves, ~10 s.
add_test(NAME offline_opt_cli_yaw_moment_bound_holds
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_yaw_moment.py $<TARGET_FILE:offline_opt>
          ${CMAKE_CURRENT_BINARY_DIR}/small_step.json ${CMAKE_CURRENT_BINARY_DIR}/cli_yaw_moment 0.002)
set_tests_properties(offline_opt_cli_yaw_moment_bound_holds PROPERTIES TIMEOUT 600)

# mirror_steps: the exported step is the mirror image of the one before, which the free
# optimum of this 4-step 0.7 m/s walk with the torso below 0.56 m is not (8 cm); ~10 s.
configure_file(small_mirror.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_mirror.json @ONLY)
add_test(NAME offline_opt_cli_mirror_steps_mirror_the_exported_step
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mirror.py $<TARGET_FILE:offline_opt>
          ${CMAKE_CURRENT_BINARY_DIR}/small_mirror.json ${CMAKE_CURRENT_BINARY_DIR}/cli_mirror 1e-3)
set_tests_properties(offline_opt_cli_mirror_steps_mirror_the_exported_step PROPERTIES TIMEOUT 600)

# Ablation (c)'s stride periodicity up a 5 deg slope: the torso's height is periodic above
# the ground, not in absolute z (which made every uphill gait infeasible); 3 steps x 5 nodes.
configure_file(small_periodic_slope.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_periodic_slope.json @ONLY)
add_test(NAME offline_opt_cli_solves_periodic_gait_up_a_slope
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt>
          -DCFG=${CMAKE_CURRENT_BINARY_DIR}/small_periodic_slope.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_periodic_slope -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_solved.cmake)
set_tests_properties(offline_opt_cli_solves_periodic_gait_up_a_slope PROPERTIES TIMEOUT 600)

# A failed solve (max_iter 1) into a folder holding a good result: exit 1, the good
# report, trajectory and header unchanged, the failure written beside them. ~5 s.
configure_file(small_step_fail.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_step_fail.json @ONLY)
add_test(NAME offline_opt_cli_failed_solve_keeps_good_result
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt>
          -DCFG=${CMAKE_CURRENT_BINARY_DIR}/small_step_fail.json
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_keeps_good
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failed_keeps_good.cmake)
set_tests_properties(offline_opt_cli_failed_solve_keeps_good_result PROPERTIES TIMEOUT 300)

# The same step in place with Hermite-Simpson collocation, 9 nodes (4 intervals; the default
# acceleration-level stance), and the forward-integration accuracy check: an RK4
# re-integration of the piecewise-quadratic torques must end within 5e-3 (rad or m) /
# 0.05 rad/s of the last node (measured 2026-12-13: 2.5e-4 / 1.1e-3; LGL 9 nodes on the
# same problem 1.3e-3 / 0.030). ~10 s.
configure_file(small_step_hs.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_step_hs.json @ONLY)
add_test(NAME offline_opt_cli_solves_small_step_hermite_simpson
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt>
          -DCFG=${CMAKE_CURRENT_BINARY_DIR}/small_step_hs.json -DTRANSCRIPTION=hermite-simpson
          -DMAX_Q_ERR=5e-3 -DMAX_QD_ERR=0.05
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_small_hs -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_solved.cmake)
set_tests_properties(offline_opt_cli_solves_small_step_hermite_simpson PROPERTIES TIMEOUT 600)

# The same step in place with the q-only LGL form ("lgl-q": q̇, q̈ substituted from D q), 9
# nodes: converged, and the forward-integration end error within 1e-3 / 0.3 rad/s. It has
# lgl's optimum: measured 2026-12-21, lgl-q 3.9e-4 / 0.233 (99 iterations), lgl on the same
# config 3.9e-4 / 0.233 (116). ~10 s on a quiet machine.
configure_file(small_step_lglq.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_step_lglq.json @ONLY)
add_test(NAME offline_opt_cli_solves_small_step_lgl_q
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt>
          -DCFG=${CMAKE_CURRENT_BINARY_DIR}/small_step_lglq.json -DTRANSCRIPTION=lgl-q
          -DMAX_Q_ERR=1e-3 -DMAX_QD_ERR=0.3
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_small_lglq -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_solved.cmake)
set_tests_properties(offline_opt_cli_solves_small_step_lgl_q PROPERTIES TIMEOUT 600)
# lgl-q warm-started from a stored lgl solution (results/library/level_0.90.json: x and the
# multipliers in lgl's layout, mapped onto the substituted problem), then 1.0 m/s from it.
add_test(NAME offline_opt_cli_warm_starts_lgl_q_from_stored_lgl
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:offline_opt>
          -DCFG=${CMAKE_SOURCE_DIR}/offline_opt/configs/warm_1mps_from_0.90_lglq.json -DTRANSCRIPTION=lgl-q
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_warm_lglq -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_solved.cmake)
set_tests_properties(offline_opt_cli_warm_starts_lgl_q_from_stored_lgl PROPERTIES TIMEOUT 600)

# Regenerates one library gait from its stored solution and compares the export with the
# stored solution and the committed header (tests/offline_opt/test_gaitlib_regen.cpp).
add_executable(test_gaitlib_regen test_gaitlib_regen.cpp)
target_link_libraries(test_gaitlib_regen PRIVATE cosmos_opt_app rtc_gaitlib GTest::gtest_main)
target_compile_definitions(test_gaitlib_regen PRIVATE COSMOS_SRC="${COSMOS_SOURCE_DIR}")
gtest_discover_tests(test_gaitlib_regen DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# Benchmark (prints figures, not a test): exact vs L-BFGS Hessian, docs/benchmarks.md.
add_executable(bench_hessian bench_hessian.cpp)
target_link_libraries(bench_hessian PRIVATE cosmos_opt_app)
# Cost terms, step times, knee and CoP of solved gaits (prints figures, not a test).
add_executable(objective_terms objective_terms.cpp)
target_link_libraries(objective_terms PRIVATE cosmos_opt_app)
# MUMPS call counter (LD_PRELOAD), for the factorizations-per-iteration figure.
include(CheckIncludeFile)
check_include_file(dmumps_c.h COSMOS_HAVE_DMUMPS_C_H)
if(COSMOS_HAVE_DMUMPS_C_H)
  add_library(mumps_calls SHARED mumps_calls.c)
  target_link_libraries(mumps_calls PRIVATE ${CMAKE_DL_LIBS})
endif()

# The paper's optimiser figures from one command (Figs. 3-6 analogues, ablation numbers):
# the real solves of configs/level_1mps.json and configs/ablations.json (~40 s on 2 cores).
add_test(NAME offline_opt_paper_figures_from_one_command
  COMMAND ${CMAKE_SOURCE_DIR}/offline_opt/scripts/paper_figures.sh ${CMAKE_CURRENT_BINARY_DIR}/paper_figures)
set_tests_properties(offline_opt_paper_figures_from_one_command PROPERTIES
  TIMEOUT 900 ENVIRONMENT "COSMOS_BUILD=${CMAKE_BINARY_DIR}")

# Sweeps: the orchestrator's pure logic, and a real one-node Slurm against the local pool.
add_subdirectory(sweep)
