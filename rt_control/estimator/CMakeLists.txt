# rtc_estimator: contact-aided invariant EKF, contact detector and kinematic
# velocity baseline. Pure C11, no allocation; also builds for Cortex-M7
# (tests/estimator checks that with arm-none-eabi-gcc).
set(RTC_ESTIMATOR_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/rtc_inekf.c
  ${CMAKE_CURRENT_SOURCE_DIR}/rtc_inekf_math.c
  ${CMAKE_CURRENT_SOURCE_DIR}/rtc_inekf_contact.c
  ${CMAKE_CURRENT_SOURCE_DIR}/rtc_inekf_kinvel.c
  CACHE INTERNAL "rtc_estimator C sources (also cross-compiled by a test)")

add_library(rtc_estimator STATIC ${RTC_ESTIMATOR_SOURCES})
target_include_directories(rtc_estimator PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                         $<INSTALL_INTERFACE:include/cosmos>)
target_compile_options(rtc_estimator PRIVATE -Wall -Wextra -Wshadow -Wdouble-promotion -Werror)
# The per-tick loops run over all 21 covariance columns; GCC 12 vectorises
# them at -O3 but not with -O2's "very cheap" cost model (about 1/3 fewer
# instructions per tick, see docs/benchmarks.md). Not for Debug builds.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang" AND NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_options(rtc_estimator PRIVATE -O3)
endif()
target_link_libraries(rtc_estimator PUBLIC m)

# The controller's velocity input: the EKF fed from rtc_core's sensor packet and
# kinematic tree. Apart from rtc_estimator, which knows nothing of the controller.
set(RTC_VELEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/rtc_velest.c CACHE INTERNAL "")
add_library(rtc_velest STATIC ${RTC_VELEST_SOURCES})
target_include_directories(rtc_velest PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                      $<INSTALL_INTERFACE:include/cosmos>)
target_link_libraries(rtc_velest PUBLIC rtc_estimator rtc_core)
target_compile_options(rtc_velest PRIVATE -Wall -Wextra -Wno-unused-parameter)

add_executable(rtc_inekf_bench bench/inekf_bench.c)
target_link_libraries(rtc_inekf_bench PRIVATE rtc_estimator)
target_compile_options(rtc_inekf_bench PRIVATE -Wall -Wextra)
