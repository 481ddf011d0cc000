# Kinematic playback on the simulator's model, rendered headless with sim_bridge's Renderer
# (or, with --view, in a GLFW window):
# lcmlog_replay (a run's LCM log, from its ground truth) and gait_video (an optimised gait's
# solution JSON, plus Figs. 3-5 from offline_opt/scripts/plot_gaits.py).
find_package(nlohmann_json 3 QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
  cosmos_missing("nlohmann/json" "nlohmann-json3-dev")
endif()

find_package(glfw3 3 QUIET)
if(NOT TARGET glfw)
  cosmos_missing("GLFW (the --view window)" "libglfw3-dev")
endif()

add_library(sim_replay STATIC pose.cpp player.cpp window.cpp)
target_include_directories(sim_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sim_replay PRIVATE -Wall -Wextra)
target_link_libraries(sim_replay PUBLIC sim_bridge_core PRIVATE glfw)

add_executable(lcmlog_replay lcmlog_replay.cpp)
target_compile_options(lcmlog_replay PRIVATE -Wall -Wextra)
target_link_libraries(lcmlog_replay PRIVATE sim_replay)

add_executable(gait_video gait_video.cpp)
target_compile_definitions(gait_video PRIVATE
  COSMOS_PLOT_GAITS="${COSMOS_SOURCE_DIR}/offline_opt/scripts/plot_gaits.py")
target_compile_options(gait_video PRIVATE -Wall -Wextra)
target_link_libraries(gait_video PRIVATE sim_replay cosmos_atomic_write nlohmann_json::nlohmann_json)
