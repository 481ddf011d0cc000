# Tests of rt_control/estimator (the InEKF, contact detector and baseline).
if(NOT TARGET rtc_estimator)
  message(STATUS "tests/estimator: rtc_estimator not built, skipping")
  return()
endif()

add_executable(test_estimator
  test_inekf.cpp
  test_inekf_robustness.cpp
  test_inekf_math.cpp
  test_contact_kinvel.cpp
  test_inekf_trajectory.cpp)
target_link_libraries(test_estimator PRIVATE rtc_estimator Eigen3::Eigen GTest::gtest_main)
add_test(NAME estimator.unit COMMAND test_estimator)
