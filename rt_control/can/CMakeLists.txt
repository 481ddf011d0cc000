# CAN layer: the MIT-mode codec (pure C11, portable) and the SocketCAN driver
# (Linux). The codec has no OS dependency so the firmware build can use it.
add_library(rtc_mitcan STATIC src/mitcan.c)
target_include_directories(rtc_mitcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(rtc_mitcan PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(rtc_mitcan PUBLIC m)

# SocketCAN driver (Linux only).
add_library(rtc_can STATIC src/rtc_can.c src/rtc_can_socket.c)
target_include_directories(rtc_can PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(rtc_can PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(rtc_can PUBLIC rtc_mitcan)

# Virtual MIT motor boards on one CAN interface (for the VM test and benches).
# Linked statically so that the VM's initramfs needs no shared libraries.
# Its motor logic (FC/FD/FE, MIT law, command watchdog) is a library for host tests.
add_library(rtc_mit_emu_model STATIC tools/mit_emu_model.c)
target_include_directories(rtc_mit_emu_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tools)
target_compile_options(rtc_mit_emu_model PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(rtc_mit_emu_model PUBLIC rtc_mitcan)
add_executable(mit_motor_emu tools/mit_motor_emu.c)
target_link_libraries(mit_motor_emu PRIVATE rtc_mit_emu_model)
target_link_options(mit_motor_emu PRIVATE -static)
target_compile_options(mit_motor_emu PRIVATE -Wall -Wextra)

# Per-tick cost of the codec and of the driver state machine (docs/benchmarks.md).
add_executable(bench_can tools/bench_can.c)
target_link_libraries(bench_can PRIVATE rtc_can)
target_compile_options(bench_can PRIVATE -Wall -Wextra)
