# cosmos_dyn: templated rigid-body dynamics of the 16-coordinate Cosmos (header-mostly).
# Only src/model_mujoco.cpp sees MuJoCo; the templates need Eigen alone.
add_library(cosmos_dyn STATIC src/model_mujoco.cpp src/impact.cpp)
target_include_directories(cosmos_dyn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmos_dyn PUBLIC Eigen3::Eigen PRIVATE mujoco::mujoco)
target_compile_options(cosmos_dyn PRIVATE -Wall -Wextra)
# The optimiser's model, for tests and tools: cosmos_dyn users pass it to RobotModel::load.
target_compile_definitions(cosmos_dyn PUBLIC
  COSMOS_DYN_OPT_MODEL="${COSMOS_MODEL_DIR}/cosmos_opt.xml")

add_executable(cosmos_dyn_bench bench/bench_dynamics.cpp)
target_link_libraries(cosmos_dyn_bench PRIVATE cosmos_dyn mujoco::mujoco)
