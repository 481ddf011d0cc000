# The replay tools (sim_bridge/replay): pose mapping (unit) and the videos' frame counts.
add_executable(test_replay_pose test_pose.cpp)
target_compile_definitions(test_replay_pose PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(test_replay_pose PRIVATE sim_replay GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(test_replay_pose TEST_PREFIX "replay.")

# An optimised gait as MP4 + Figs. 3-5 (~1.3 s of gait at 50 fps, 320x240: a few seconds).
add_test(NAME replay.gait_video
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_video.py gait
                 $<TARGET_FILE:gait_video> ${COSMOS_SOURCE_DIR}/offline_opt/results/library/level_0.50.json
                 ${CMAKE_CURRENT_BINARY_DIR}/gait_video)
set_tests_properties(replay.gait_video PROPERTIES TIMEOUT 120)

# The replay tools' one argument form (parse_video_args).
add_executable(test_replay_args test_video_args.cpp)
target_link_libraries(test_replay_args PRIVATE sim_replay GTest::gtest_main)
gtest_discover_tests(test_replay_args TEST_PREFIX "replay.")
