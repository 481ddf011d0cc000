# In-process closed loop: rtc_core + rtc_velest stepped against MuJoCo 2.2.2 in lockstep,
# with no LCM in between. Deterministic and fast: the rt_control tests and tuning use it;
# the scenario runner (tools/scenario) runs the same controller as separate processes.
add_library(rtc_mj_harness STATIC mj_harness.cpp mj_slope.cpp gait_compare.cpp)
target_include_directories(rtc_mj_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtc_mj_harness PUBLIC rtc_core rtc_velest mujoco::mujoco)

add_executable(rtc_sim_loop rtc_sim_loop.cpp)
target_compile_definitions(rtc_sim_loop PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(rtc_sim_loop PRIVATE rtc_mj_harness)
