# Host tests of the CAN layer (no kernel CAN needed), the fuzz target and the
# VM hardware-in-loop test (label vm).
add_executable(test_can test_mitcan.cc test_rtc_can.cc)
target_link_libraries(test_can PRIVATE rtc_can GTest::gtest_main)
add_test(NAME can_host COMMAND test_can)
set_tests_properties(can_host PROPERTIES LABELS "can" TIMEOUT 120)

# The VM hardware-in-loop test: driver + emulator + candump on real vcan in a
# qemu VM. Programs are static so the initramfs needs no shared libraries.
add_executable(can_vmtest vm/can_vmtest.c)
target_link_libraries(can_vmtest PRIVATE rtc_can)
target_link_options(can_vmtest PRIVATE -static)
target_compile_options(can_vmtest PRIVATE -Wall -Wextra)

add_test(NAME can_vm
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vm/run_vm_test.sh
          --cache ${CMAKE_BINARY_DIR}/can_vm_cache
          --emu $<TARGET_FILE:mit_motor_emu> --vmtest $<TARGET_FILE:can_vmtest>)
# RUN_SERIAL: TCG is CPU-bound and the 1 kHz cases need the two cores.
set_tests_properties(can_vm PROPERTIES LABELS "vm;can" SKIP_RETURN_CODE 77
                     TIMEOUT 900 RUN_SERIAL TRUE)
