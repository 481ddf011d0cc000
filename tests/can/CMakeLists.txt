# Host tests of the CAN layer (no kernel CAN needed), the fuzz target and the
# VM hardware-in-loop test (label vm).
add_executable(test_can test_mitcan.cc test_rtc_can.cc test_mit_emu_model.cc)
target_link_libraries(test_can PRIVATE rtc_can rtc_mit_emu_model GTest::gtest_main)
add_test(NAME can_host COMMAND test_can)
set_tests_properties(can_host PROPERTIES LABELS "can" TIMEOUT 120)

# The VM hardware-in-loop test: driver + emulator + candump on real vcan in a
# qemu VM. Programs are static so the initramfs needs no shared libraries.
add_executable(can_vmtest vm/can_vmtest.c)
target_link_libraries(can_vmtest PRIVATE rtc_can)
target_link_options(can_vmtest PRIVATE -static)
target_compile_options(can_vmtest PRIVATE -Wall -Wextra)

# Case 6 (rt_control --realtime --motors can on the emulated boards) gets its
# IMU/F-T STATE from this publisher.
add_executable(can_vm_state_pub vm/state_pub.c)
target_link_libraries(can_vm_state_pub PRIVATE cosmos_lcm_c)
target_compile_options(can_vm_state_pub PRIVATE -Wall -Wextra)

# Case 5 (the MuJoCo robot, sim_bridge as the CAN motors, rt_control --motors can) needs
# sim_bridge; without it the VM runs cases 1-4 and says so.
set(_robot_args)
if(TARGET sim_bridge)
  set(_robot_args --sim-bridge $<TARGET_FILE:sim_bridge> --rt-control $<TARGET_FILE:rt_control>
      --state-pub $<TARGET_FILE:can_vm_state_pub> --models ${COSMOS_MODEL_DIR})
else()
  message(WARNING "can_vm: sim_bridge target missing: VM case 5 (robot over vcan) NOT run")
endif()
add_test(NAME can_vm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vm/run_vm_test.sh
          --cache ${CMAKE_BINARY_DIR}/can_vm_cache
          --emu $<TARGET_FILE:mit_motor_emu> --vmtest $<TARGET_FILE:can_vmtest> ${_robot_args})
# RUN_SERIAL: TCG is CPU-bound; the real-time cases need all the CPU they can get.
set_tests_properties(can_vm PROPERTIES LABELS "vm;can" SKIP_RETURN_CODE 77
                     TIMEOUT 900 RUN_SERIAL TRUE)

# libFuzzer target for the reply parser, error-frame decoder and receive path,
# built with clang-14 (the project compiler is gcc) and run for a bounded time.
find_program(CLANG14 clang-14)
set(_fuzz_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_can_parser.c
    ${COSMOS_SOURCE_DIR}/rt_control/can/src/mitcan.c
    ${COSMOS_SOURCE_DIR}/rt_control/can/src/rtc_can.c)
if(CLANG14)
  set(_fuzz_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_can_parser)
  add_custom_command(OUTPUT ${_fuzz_bin}
    COMMAND ${CLANG14} -std=c11 -g -O1 -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=all
            -I${COSMOS_SOURCE_DIR}/rt_control/can/include ${_fuzz_src} -lm -o ${_fuzz_bin}
    DEPENDS ${_fuzz_src} ${COSMOS_SOURCE_DIR}/rt_control/can/include/mitcan.h
            ${COSMOS_SOURCE_DIR}/rt_control/can/include/rtc_can.h
    COMMENT "Building the CAN parser fuzzer with clang-14")
  add_custom_target(fuzz_can_parser_bin ALL DEPENDS ${_fuzz_bin})
  add_test(NAME can_fuzz
    COMMAND ${_fuzz_bin} -max_total_time=20 -rss_limit_mb=1024 -print_final_stats=1
            ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
  set_tests_properties(can_fuzz PROPERTIES LABELS "can;fuzz" TIMEOUT 120)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
else()
  cosmos_unavailable_test(can_fuzz 1 "can_fuzz: clang-14 not found: install clang-14 libfuzzer-14-dev libclang-rt-14-dev (scripts/setup.sh)")
  set_tests_properties(can_fuzz PROPERTIES LABELS "can;fuzz")
endif()

# The codec must also build for the Cortex-M7 firmware (docs/CONVENTIONS.md).
find_program(ARM_GCC arm-none-eabi-gcc)
if(ARM_GCC)
  add_test(NAME can_codec_cortex_m7
    COMMAND ${ARM_GCC} -mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -std=c11
            -Wall -Wextra -Wpedantic -Werror -O2
            -I${COSMOS_SOURCE_DIR}/rt_control/can/include
            -c ${COSMOS_SOURCE_DIR}/rt_control/can/src/mitcan.c
            -o ${CMAKE_CURRENT_BINARY_DIR}/mitcan_cortex_m7.o)
  set_tests_properties(can_codec_cortex_m7 PROPERTIES LABELS "can")
endif()

# The DBC (rt_control/can/mitcan.dbc) against the C codec, decoded with cantools (PyPI,
# installed by scripts/setup.sh); SKIP (77) if cantools is missing.
add_executable(mitcan_frames mitcan_frames.c)
target_link_libraries(mitcan_frames PRIVATE rtc_mitcan)
target_compile_options(mitcan_frames PRIVATE -Wall -Wextra)
add_test(NAME can_dbc COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_mitcan_dbc.py
         $<TARGET_FILE:mitcan_frames> ${COSMOS_SOURCE_DIR}/rt_control/can/mitcan.dbc)
set_tests_properties(can_dbc PROPERTIES LABELS "can" TIMEOUT 60 SKIP_RETURN_CODE 77)
