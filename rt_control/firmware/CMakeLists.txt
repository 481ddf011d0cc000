# Bare-metal Cortex-M7 link of rtc_core with arm-none-eabi-gcc + newlib (Debian
# gcc-arm-none-eabi, libnewlib-arm-none-eabi). Built by a custom command so the host
# toolchain stays the project's; the ctest check reads the symbols with nm.
find_program(ARM_GCC arm-none-eabi-gcc)
find_program(ARM_NM arm-none-eabi-nm)
find_program(ARM_SIZE arm-none-eabi-size)
if(NOT ARM_GCC OR NOT ARM_NM)
  message(FATAL_ERROR "cosmos: arm-none-eabi-gcc not found: install the Debian packages "
                      "'gcc-arm-none-eabi' 'libnewlib-arm-none-eabi' (or run scripts/setup.sh)")
endif()
set(_elf ${CMAKE_CURRENT_BINARY_DIR}/rtc_firmware.elf)
set(_src ${CMAKE_CURRENT_SOURCE_DIR}/fw_main.c ${RTC_CORE_SOURCES} ${RTC_KIN_SOURCES}
         ${RTC_GAITLIB_SOURCES} ${RTC_ESTIMATOR_SOURCES} ${RTC_VELEST_SOURCES})
set(_inc -I${CMAKE_SOURCE_DIR}/rt_control/core/include -I${CMAKE_SOURCE_DIR}/rt_control/core/src
         -I${CMAKE_SOURCE_DIR}/gaitlib/include -I${CMAKE_SOURCE_DIR}/rt_control/estimator)
set(_flags -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb -std=c11 -O2 -Wall
           -ffunction-sections -fdata-sections --specs=nano.specs -nostartfiles
           -Wl,--gc-sections -Wl,-T,${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld
           -Wl,-Map,${CMAKE_CURRENT_BINARY_DIR}/rtc_firmware.map)
add_custom_command(
  OUTPUT ${_elf}
  COMMAND ${ARM_GCC} ${_flags} ${_inc} ${_src} -lm -o ${_elf}
  COMMAND ${ARM_SIZE} ${_elf}
  DEPENDS ${_src} ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m7.ld rtc_gaitlib_hash_check
          ${RTC_GAITLIB_HEADER}
  COMMENT "arm-none-eabi-gcc: bare-metal Cortex-M7 image of rtc_core")
add_custom_target(rtc_firmware ALL DEPENDS ${_elf})
add_test(NAME rt_control.firmware_links_no_malloc_free_printf
         COMMAND ${CMAKE_COMMAND} -DNM=${ARM_NM} -DELF=${_elf}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
