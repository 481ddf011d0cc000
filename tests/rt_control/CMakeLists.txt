# rt_control tests: C code tested from C++ gtest; MuJoCo is linked by tests only
# (in-process, through sim_bridge/inproc's harness).

function(rtc_gtest name)
  add_executable(${name} ${name}.cpp)
  target_compile_definitions(${name} PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
  target_link_libraries(${name} PRIVATE rtc_mj_harness GTest::gtest_main)
  add_test(NAME rt_control.${name} COMMAND ${name})
endfunction()
rtc_gtest(test_kinematics)
rtc_gtest(test_gait_generation)
rtc_gtest(test_safety)
rtc_gtest(test_closed_loop)

# Allocation counting: a shared library linked before libc interposes on every malloc.
add_library(rtc_alloc_counter SHARED alloc_counter.c)
add_executable(test_daemon test_daemon.cpp)
target_link_libraries(test_daemon PRIVATE rtc_alloc_counter rtcd GTest::gtest_main)
add_test(NAME rt_control.test_daemon COMMAND test_daemon)

# The rt_control process: exit codes (latched fault 4, sensor loss 5 after damping, 0).
add_executable(test_daemon_exit test_daemon_exit.cpp)
target_include_directories(test_daemon_exit PRIVATE ${COSMOS_SOURCE_DIR}/tests/sim_bridge)
target_compile_definitions(test_daemon_exit PRIVATE RTC_CONTROL_BIN="$<TARGET_FILE:rt_control>")
target_link_libraries(test_daemon_exit PRIVATE rtcd GTest::gtest_main)
add_dependencies(test_daemon_exit rt_control)
add_test(NAME rt_control.test_daemon_exit COMMAND test_daemon_exit)
set_tests_properties(rt_control.test_daemon_exit PROPERTIES TIMEOUT 120)

# The LCM closed loop with sim_bridge: separate processes over real LCM.
add_executable(test_lcm_closed_loop test_lcm_closed_loop.cpp)
target_compile_definitions(test_lcm_closed_loop PRIVATE
  COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}" RTC_CONTROL_BIN="$<TARGET_FILE:rt_control>"
  SIM_BRIDGE_BIN="$<TARGET_FILE:sim_bridge>")
target_link_libraries(test_lcm_closed_loop PRIVATE cosmos_lcm_c GTest::gtest_main)
add_dependencies(test_lcm_closed_loop rt_control sim_bridge)
add_test(NAME rt_control.test_lcm_closed_loop COMMAND test_lcm_closed_loop)
set_tests_properties(rt_control.test_lcm_closed_loop PROPERTIES TIMEOUT 120)

add_executable(rtc_bench rtc_bench.cpp)
target_compile_definitions(rtc_bench PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(rtc_bench PRIVATE rtc_mj_harness rtcd)

# The daemon's motor backend (LCM or CAN) against the CAN driver's fake bus.
add_executable(test_daemon_can test_daemon_can.cpp)
target_include_directories(test_daemon_can PRIVATE ${COSMOS_SOURCE_DIR}/tests/can)
target_link_libraries(test_daemon_can PRIVATE rtcd GTest::gtest_main)
add_test(NAME rt_control.test_daemon_can COMMAND test_daemon_can)

# Slope handling (slope.c): stand, step and walk on a tilted floor, in-process.
rtc_gtest(test_slope)

# Determinism: the in-process Case 1 (and a slope walk) twice, outputs byte-identical.
add_test(NAME rt_control.determinism_inproc
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rtc_sim_loop>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/determinism.cmake)
set_tests_properties(rt_control.determinism_inproc PROPERTIES LABELS "determinism" TIMEOUT 60)
