# rt_control: pure C. Must not link MuJoCo, Ipopt or C++.
add_subdirectory(core)
add_subdirectory(estimator)
add_subdirectory(can)
add_subdirectory(lcm_local)
add_subdirectory(daemon)
add_subdirectory(firmware)
