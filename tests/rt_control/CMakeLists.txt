# rt_control tests: C code tested from C++ gtest; MuJoCo is linked by tests only.
add_library(rtc_mj_harness STATIC mj_harness.cpp)
target_link_libraries(rtc_mj_harness PUBLIC rtc_core mujoco::mujoco)

add_executable(rtc_sim_loop rtc_sim_loop_main.cpp)
target_compile_definitions(rtc_sim_loop PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(rtc_sim_loop PRIVATE rtc_mj_harness)

function(rtc_gtest name)
  add_executable(${name} ${name}.cpp)
  target_compile_definitions(${name} PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
  target_link_libraries(${name} PRIVATE rtc_mj_harness GTest::gtest_main)
  add_test(NAME rt_control.${name} COMMAND ${name})
endfunction()
rtc_gtest(test_kinematics)
rtc_gtest(test_gaitgen)
rtc_gtest(test_safety)
rtc_gtest(test_closed_loop)

# Allocation counting: a shared library linked before libc interposes on every malloc.
add_library(rtc_alloc_counter SHARED alloc_counter.c)
add_executable(test_daemon test_daemon.cpp)
target_link_libraries(test_daemon PRIVATE rtc_alloc_counter rtcd GTest::gtest_main)
add_test(NAME rt_control.test_daemon COMMAND test_daemon)
