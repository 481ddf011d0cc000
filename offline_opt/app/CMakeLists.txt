# The offline_opt program: JSON config, the robot model, the runs (solve, warm starts,
# reports), the solutions' analysis and the gait-library header export.
find_package(nlohmann_json 3 QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
  cosmos_missing("nlohmann/json" "nlohmann-json3-dev")
endif()

add_library(cosmos_opt_app STATIC config.cpp robot.cpp solution.cpp run.cpp export.cpp)
target_include_directories(cosmos_opt_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmos_opt_app PUBLIC cosmos_opt_formulation cosmos_opt_ipopt
  cosmos_gaitlib_writer mujoco::mujoco nlohmann_json::nlohmann_json)
target_compile_options(cosmos_opt_app PRIVATE -Wall -Wextra)

add_executable(offline_opt main.cpp)
target_link_libraries(offline_opt PRIVATE cosmos_opt_app)
