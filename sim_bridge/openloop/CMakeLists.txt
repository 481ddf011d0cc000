# openloop_replay: an optimised gait played open loop in MuJoCo (README.md).
find_package(nlohmann_json 3 QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
  cosmos_missing("nlohmann/json" "nlohmann-json3-dev")
endif()

add_library(sim_openloop STATIC openloop.cpp)
target_include_directories(sim_openloop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sim_openloop PRIVATE -Wall -Wextra)
target_link_libraries(sim_openloop PUBLIC mujoco::mujoco PRIVATE nlohmann_json::nlohmann_json)

add_executable(openloop_replay main.cpp)
target_compile_definitions(openloop_replay PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_compile_options(openloop_replay PRIVATE -Wall -Wextra)
target_link_libraries(openloop_replay PRIVATE sim_openloop)
