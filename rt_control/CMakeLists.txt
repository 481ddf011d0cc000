# rt_control: pure C. Must not link MuJoCo, Ipopt or C++.
foreach(part gaitlib core estimator can daemon firmware)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
