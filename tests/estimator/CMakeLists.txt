# Tests of rt_control/estimator (the InEKF, contact detector and baseline).
if(NOT TARGET rtc_estimator)
  message(STATUS "tests/estimator: rtc_estimator not built, skipping")
  return()
endif()

add_executable(test_estimator
  test_inekf.cpp
  test_inekf_robustness.cpp
  test_inekf_math.cpp
  test_contact_kinvel.cpp
  test_inekf_trajectory.cpp)
target_link_libraries(test_estimator PRIVATE rtc_estimator Eigen3::Eigen GTest::gtest_main)
include(GoogleTest)
# One ctest entry per gtest case, so -j2 spreads them and failures name the behaviour.
gtest_discover_tests(test_estimator TEST_PREFIX "estimator." DISCOVERY_TIMEOUT 30)

# Allocation counter: heap calls from the static library are redirected to
# counting wrappers in test_alloc.cpp.
add_executable(test_estimator_alloc test_alloc.cpp)
target_link_libraries(test_estimator_alloc PRIVATE rtc_estimator Eigen3::Eigen GTest::gtest_main)
target_link_options(test_estimator_alloc PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc -Wl,--wrap=free)
add_test(NAME estimator.no_allocation COMMAND test_estimator_alloc)

# Cortex-M7 build of the library with no heap/stdio symbols (Debian's
# gcc-arm-none-eabi + libnewlib-arm-none-eabi).
find_program(ARM_GCC arm-none-eabi-gcc)
find_program(ARM_NM arm-none-eabi-nm)
# A missing toolchain makes this test fail loudly (arm_check.cmake says which
# package), never skip silently.
add_test(NAME estimator.cortex_m7_build
  COMMAND ${CMAKE_COMMAND} -DCC=${ARM_GCC} -DNM=${ARM_NM}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/arm_objs
          -DINC=${COSMOS_SOURCE_DIR}/rt_control/estimator
          "-DSOURCES=${RTC_ESTIMATOR_SOURCES}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/arm_check.cmake)

# Replay of recorded runs through the controller's velocity input (rtc_velest), for
# parameter comparison on identical data (docs/benchmarks.md, ## Estimator).
add_executable(inekf_replay inekf_replay.cpp)
target_link_libraries(inekf_replay PRIVATE rtc_velest cosmos_lcm_c)
# The velocity input: the baseline's J qd against the tree's FK.
add_executable(test_velest test_velest.cpp)
target_link_libraries(test_velest PRIVATE rtc_velest GTest::gtest_main)
gtest_discover_tests(test_velest TEST_PREFIX "estimator." DISCOVERY_TIMEOUT 30)

# Closed loop through the real processes (sim_bridge + the rt_control daemon over LCM, in
# lockstep, with IMU/encoder noise): the EKF's forward velocity error must be below the
# baseline's while stepping in place and walking at 0.5 m/s, and within the 0.03 m/s goal
# while walking (velocity_accuracy.py --check states the criteria). Ports 7820-7821.
# name scenario port: each run checked by velocity_accuracy.py --check.
function(estimator_closed_loop name scen port)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME estimator.${name}
    COMMAND ${CMAKE_COMMAND} -DRUNNER=${COSMOS_SOURCE_DIR}/tools/scenario/run_scenario.py
            -DCHECK=${COSMOS_SOURCE_DIR}/rt_control/estimator/bench/velocity_accuracy.py
            -DSCEN=${scen} -DOUT=${_out} -DBUILD=${CMAKE_BINARY_DIR} -DPORT=${port}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop.cmake)
  set_tests_properties(estimator.${name} PROPERTIES TIMEOUT 240)
endfunction()
estimator_closed_loop(closed_loop_beats_baseline
  ${COSMOS_SOURCE_DIR}/rt_control/estimator/bench/scenarios/est_ci_walk.json 7820)
# Case 1 (0 -> 1 m/s -> 0, 20 s): the same criteria at 1 m/s.
estimator_closed_loop(closed_loop_beats_baseline_1mps ${COSMOS_SOURCE_DIR}/scenarios/level_walk.json 7821)
