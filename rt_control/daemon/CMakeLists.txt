# rt_control daemon (Linux, C): rtc_core over LCM.
add_library(rtcd STATIC rtcd.c rtcd_velest.c)
target_include_directories(rtcd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtcd PUBLIC rtc_core rtc_estimator cosmos_lcm_c)
target_compile_options(rtcd PRIVATE -Wall -Wextra -Wno-unused-parameter)

add_executable(rt_control main.c)
target_link_libraries(rt_control PRIVATE rtcd)
target_compile_options(rt_control PRIVATE -Wall -Wextra)

# rt_control/CMakeLists.txt (the lead's) does not list firmware/: add it from here, after
# every part it may link. Remove this once the list names firmware.
if(NOT TARGET rtc_firmware AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../firmware/CMakeLists.txt)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../firmware ${CMAKE_BINARY_DIR}/rt_control/firmware)
endif()
