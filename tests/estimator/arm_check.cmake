# Cross-compiles every rtc_estimator source for Cortex-M7 (double-precision FPU,
# newlib) and fails if an object references heap, stdio or exit symbols.
# Usage: cmake -DCC=arm-none-eabi-gcc -DNM=arm-none-eabi-nm -DOUT=<dir>
#              -DINC=<include dir> "-DSOURCES=a.c;b.c" -P arm_check.cmake
if(NOT CC OR NOT NM OR NOT EXISTS "${CC}" OR NOT EXISTS "${NM}")
  message(FATAL_ERROR "arm_check: arm-none-eabi-gcc/nm not found (CC='${CC}', NM='${NM}'): "
                      "install gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi")
endif()
file(MAKE_DIRECTORY ${OUT})
set(objs)
foreach(src ${SOURCES})
  get_filename_component(name ${src} NAME_WE)
  set(obj ${OUT}/${name}.o)
  execute_process(
    COMMAND ${CC} -std=c11 -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -O2
            -Wall -Wextra -Werror -I${INC} -c ${src} -o ${obj}
    RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "arm_check: ${src} does not compile for Cortex-M7:\n${err}")
  endif()
  list(APPEND objs ${obj})
endforeach()
execute_process(COMMAND ${NM} -u ${objs} OUTPUT_VARIABLE undef RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "arm_check: ${NM} failed")
endif()
set(forbidden malloc calloc realloc free _sbrk printf fprintf sprintf snprintf puts putchar
    fwrite exit abort __assert_func _malloc_r _free_r)
string(REGEX MATCHALL "[ \t]U [A-Za-z_0-9]+" refs "${undef}")
set(bad)
foreach(r ${refs})
  string(REGEX REPLACE "^[ \t]U " "" sym "${r}")
  list(FIND forbidden ${sym} i)
  if(NOT i EQUAL -1)
    list(APPEND bad ${sym})
  endif()
endforeach()
string(REGEX REPLACE "\n" " " undef_line "${undef}")
if(bad)
  message(FATAL_ERROR "arm_check: forbidden symbols referenced: ${bad}")
endif()
message(STATUS "arm_check: OK, undefined symbols: ${undef_line}")
