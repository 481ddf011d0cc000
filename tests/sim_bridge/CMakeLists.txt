# sim_bridge tests: wire-level command checks (unit), then the daemon and its commanders
# as separate processes over real LCM, each test on its own udpm port and channel prefix.
add_executable(test_sim_cmd_check test_cmd_check.cpp)
target_link_libraries(test_sim_cmd_check PRIVATE sim_bridge_core GTest::gtest_main)
add_executable(test_sim_world test_world.cpp)
target_compile_definitions(test_sim_world PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(test_sim_world PRIVATE sim_bridge_core GTest::gtest_main)

add_executable(test_sim_can_motors test_can_motors.cpp)
target_include_directories(test_sim_can_motors PRIVATE ${COSMOS_SOURCE_DIR}/tests/can)
target_link_libraries(test_sim_can_motors PRIVATE sim_bridge_core GTest::gtest_main)

find_program(CHRT_EXECUTABLE chrt REQUIRED)  # util-linux: a child under SCHED_FIFO from exec
set(_exes
  CHRT_EXE="${CHRT_EXECUTABLE}"
  SIM_BRIDGE_EXE="$<TARGET_FILE:sim_bridge>"
  PD_HOLD_EXE="$<TARGET_FILE:pd_hold>"
  FFPROBE_EXE="${FFPROBE_EXECUTABLE}")
foreach(t test_bridge_run test_bridge_bad_input test_bridge_video)
  add_executable(${t} ${t}.cpp)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${t} PRIVATE ${_exes})
  target_link_libraries(${t} PRIVATE cosmos_lcm_c cosmos_lcm GTest::gtest_main Threads::Threads)
  add_dependencies(${t} sim_bridge pd_hold)
endforeach()

include(GoogleTest)
gtest_discover_tests(test_sim_cmd_check TEST_PREFIX "sim_bridge.")
gtest_discover_tests(test_sim_world TEST_PREFIX "sim_bridge.")
gtest_discover_tests(test_sim_can_motors TEST_PREFIX "sim_bridge.")
# RUN_SERIAL: the real-time runs need the CPUs at 1 kHz (in CI beside other tests, 198 of
# 600 commands arrived in time in RealtimeHoldsAGoodCommandFor20msThenDamps).
gtest_discover_tests(test_bridge_run TEST_PREFIX "sim_bridge." PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
gtest_discover_tests(test_bridge_bad_input TEST_PREFIX "sim_bridge." PROPERTIES TIMEOUT 120)
gtest_discover_tests(test_bridge_video TEST_PREFIX "sim_bridge." PROPERTIES TIMEOUT 300)

add_executable(test_openloop test_openloop.cpp)
target_compile_definitions(test_openloop PRIVATE
  COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}" COSMOS_SOURCE_DIR="${COSMOS_SOURCE_DIR}"
  OPENLOOP_EXE="$<TARGET_FILE:openloop_replay>")
target_link_libraries(test_openloop PRIVATE sim_openloop cosmos_lcm_c cosmos_lcm GTest::gtest_main Threads::Threads)
add_dependencies(test_openloop openloop_replay)
gtest_discover_tests(test_openloop TEST_PREFIX "sim_bridge." PROPERTIES TIMEOUT 60)
