# cosmos_dyn: templated rigid-body dynamics of the 16-coordinate Cosmos (header-mostly).
# Only src/model_mujoco.cpp sees MuJoCo; the templates need Eigen alone.
add_library(cosmos_dyn STATIC src/model_mujoco.cpp src/impact.cpp src/defect.cpp)
target_include_directories(cosmos_dyn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosmos_dyn PUBLIC Eigen3::Eigen PRIVATE mujoco::mujoco)
target_compile_options(cosmos_dyn PRIVATE -Wall -Wextra)
# Second-order duals (dual2.hpp) make fixed-size matrices big: a 16x16 of Dual2<32> is
# 1.2 MB, over Eigen's 128 kB compile-time check. The Hessian code keeps a whole
# evaluation under ~4 MB of stack (main thread: 8 MB); the define changes no layout.
target_compile_definitions(cosmos_dyn PUBLIC EIGEN_STACK_ALLOCATION_LIMIT=4194304)
# The dual-number templates are instantiated in the users' code: -O3 there (GCC 12
# vectorises the fixed-length derivative loops only at -O3) halves the cost of Dual2
# Hessians and Dual Jacobians (measured: docs/benchmarks.md, offline_opt Hessian).
target_compile_options(cosmos_dyn PUBLIC $<$<NOT:$<CONFIG:Debug>>:-O3>)
# The optimiser's model, for tests and tools: cosmos_dyn users pass it to RobotModel::load.
target_compile_definitions(cosmos_dyn PUBLIC
  COSMOS_DYN_OPT_MODEL="${COSMOS_MODEL_DIR}/cosmos_opt.xml")

add_executable(cosmos_dyn_bench bench/bench_dynamics.cpp)
target_link_libraries(cosmos_dyn_bench PRIVATE cosmos_dyn mujoco::mujoco)
