# cosmos_dyn (offline_opt/dynamics) against MuJoCo 2.2.2, and its autodiff and impact map.
add_executable(offline_opt_dynamics_tests test_rbd_vs_mujoco.cpp test_autodiff_impact.cpp)
target_link_libraries(offline_opt_dynamics_tests PRIVATE cosmos_dyn mujoco::mujoco GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(offline_opt_dynamics_tests)
