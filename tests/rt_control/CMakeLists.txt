# rt_control tests: C code tested from C++ gtest; MuJoCo is linked by tests only.
add_library(rtc_mj_harness STATIC mj_harness.cpp)
target_link_libraries(rtc_mj_harness PUBLIC rtc_core mujoco::mujoco)

add_executable(rtc_sim_loop rtc_sim_loop_main.cpp)
target_compile_definitions(rtc_sim_loop PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(rtc_sim_loop PRIVATE rtc_mj_harness)
