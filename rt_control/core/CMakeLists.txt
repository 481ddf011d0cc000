# rtc_core: the controller, pure C11 (no MuJoCo, no C++, no allocation).
set(_rtc_warn -Wall -Wextra -Wshadow -Wdouble-promotion -Wno-unused-parameter)

# Kinematics only: needs the gait-library types, not the generated library, so the
# bootstrap gait generator (tools/bootstrap_gaits) can use the controller's own IK.
add_library(rtc_kin STATIC src/kin.c)
target_include_directories(rtc_kin PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(rtc_kin PRIVATE ${_rtc_warn})
target_link_libraries(rtc_kin PUBLIC rtc_gaitlib_types m)
set_target_properties(rtc_kin PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(RTC_CORE_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/src/gait_generation.c
    ${CMAKE_CURRENT_SOURCE_DIR}/src/measure.c ${CMAKE_CURRENT_SOURCE_DIR}/src/ik_targets.c
    ${CMAKE_CURRENT_SOURCE_DIR}/src/walk.c ${CMAKE_CURRENT_SOURCE_DIR}/src/torques.c
    ${CMAKE_CURRENT_SOURCE_DIR}/src/rtc.c ${CMAKE_CURRENT_SOURCE_DIR}/src/slope.c CACHE INTERNAL "")
set(RTC_KIN_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/kin.c CACHE INTERNAL "")
add_library(rtc_core STATIC ${RTC_CORE_SOURCES})
target_include_directories(rtc_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(rtc_core PRIVATE ${_rtc_warn})
target_link_libraries(rtc_core PUBLIC rtc_kin rtc_gaitlib)
set_target_properties(rtc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The selection of rtc_gait_select as a command, for the scenario tools (opt_vs_sim.py).
add_executable(rtc_gait_pick tools/rtc_gait_pick.c)
target_link_libraries(rtc_gait_pick PRIVATE rtc_core)
target_compile_options(rtc_gait_pick PRIVATE ${_rtc_warn})
