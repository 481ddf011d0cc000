# rt_control daemon (Linux, C): rtc_core over LCM.
add_library(rtcd STATIC rtcd.c rtcd_profile.c rtcd_motors.c rtcd_check.c)
target_include_directories(rtcd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rtcd PUBLIC rtc_core rtc_velest rtc_can cosmos_lcm_c lcm_local)
target_compile_options(rtcd PRIVATE -Wall -Wextra -Wno-unused-parameter)

add_executable(rt_control main.c)
target_link_libraries(rt_control PRIVATE rtcd)
target_compile_options(rt_control PRIVATE -Wall -Wextra)
