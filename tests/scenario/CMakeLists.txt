# Scenario runner tests (tools/scenario). UDP ports 7850-7899 only.
add_executable(test_profile test_profile.cpp)
target_link_libraries(test_profile PRIVATE rtcd GTest::gtest_main)
add_test(NAME scenario.test_profile COMMAND test_profile)

set(_py /usr/bin/python3)
set(_runner ${COSMOS_SOURCE_DIR}/tools/scenario/run_scenario.py)
set(_t ${CMAKE_CURRENT_SOURCE_DIR})
set(_out ${CMAKE_CURRENT_BINARY_DIR})

add_test(NAME scenario.validation COMMAND ${_py} ${_t}/test_validation.py ${_runner} ${CMAKE_BINARY_DIR})
set_tests_properties(scenario.validation PROPERTIES TIMEOUT 60)
add_test(NAME scenario.gait_pick COMMAND ${_py} ${_t}/test_gait_pick.py ${COSMOS_SOURCE_DIR}/tools/scenario ${CMAKE_BINARY_DIR})

# Runs of real processes. Each check has its own ports (7851-7869).
function(scenario_check name check scen port timeout)
  add_test(NAME scenario.${name} COMMAND ${_py} ${_t}/run_checks.py ${check} ${_runner}
           ${CMAKE_BINARY_DIR} ${COSMOS_SOURCE_DIR}/scenarios/${scen} ${_out}/${name} ${port})
  set_tests_properties(scenario.${name} PROPERTIES TIMEOUT ${timeout})
endfunction()
scenario_check(ci_level_short pass_ovs ci_level_short.json 7851 180)
scenario_check(killed killed ci_level_short.json 7860 120)
scenario_check(determinism determinism ci_level_short.json 7852 300)
scenario_check(video_smoke video ci_smoke_video.json 7854 300)
scenario_check(interrupt interrupt level_walk.json 7855 60)
# The paper's two cases, full length (lockstep, no video: ~15-40 s wall each).
# Case 1 passes its criteria (no fall, plateau speed error <= 0.05 m/s, CoG height band).
scenario_check(level_walk_full pass level_walk.json 7856 300)
# Case 2 passes: 5 deg slope at 0.2 m/s, no fall, plateau speed error, CoM climbing
# linearly (fit residual) at the rate the slope implies (scenarios/slope_walk.json).
scenario_check(slope_walk_full pass slope_walk.json 7857 300)

add_test(NAME scenario.analysis_definitions COMMAND ${_py} ${_t}/test_analyze.py ${COSMOS_SOURCE_DIR}/tools/scenario)
# docs/results.md's row logic (results_md.py, opt_claims.py) and the per-step table.
add_test(NAME scenario.results_rows COMMAND ${_py} ${_t}/test_results_md.py ${COSMOS_SOURCE_DIR}/tools/scenario)
add_test(NAME scenario.lcmlog_truncated COMMAND ${_py} ${_t}/test_lcmlog.py
         ${COSMOS_SOURCE_DIR}/tools/scenario ${CMAKE_BINARY_DIR})
# Libraries walked side by side in process (tools/scenario/library_closed_loop.py), on the
# committed library; ~30 s.
add_test(NAME scenario.library_closed_loop COMMAND ${_py} ${_t}/test_library_closed_loop.py
         ${COSMOS_SOURCE_DIR}/tools/scenario ${CMAKE_BINARY_DIR} ${_out}/library_closed_loop)
set_tests_properties(scenario.library_closed_loop PROPERTIES TIMEOUT 600)
# The tools' one atomic write (atomic_file.py: fsync, rename, folder fsync, no temp left).
add_test(NAME scenario.atomic_file COMMAND ${_py} ${_t}/test_atomic_file.py ${COSMOS_SOURCE_DIR}/tools/scenario)
add_test(NAME scenario.slope_fit COMMAND ${_py} ${_t}/test_slope_fit.py ${COSMOS_SOURCE_DIR}/tools/scenario)
# Real time (SCHED_FIFO, needs root as here): completes and reports its timing; 3 s.
scenario_check(realtime_smoke realtime ci_smoke_video.json 7858 120)
# Ctrl-C in real time: no process left behind (the stall witnesses included); ~5 s.
scenario_check(interrupt_realtime interrupt_realtime variants/walk05_base.json 7859 60)

# The real-time run's log (no live video) replayed into an MP4 by sim_bridge/replay's
# lcmlog_replay; ffprobe counts the frames its ground truth implies (~3 s at 30 fps).
set_tests_properties(scenario.realtime_smoke PROPERTIES FIXTURES_SETUP scn_realtime_log)
add_test(NAME scenario.replay_realtime_log
         COMMAND ${_py} ${COSMOS_SOURCE_DIR}/tests/replay/check_video.py lcmlog
                 $<TARGET_FILE:lcmlog_replay> ${_out}/realtime_smoke/run.lcmlog
                 ${_out}/realtime_smoke/replay.mp4 ${COSMOS_LCM_PYTHON_DIR})
set_tests_properties(scenario.replay_realtime_log PROPERTIES TIMEOUT 120
                     FIXTURES_REQUIRED scn_realtime_log)
