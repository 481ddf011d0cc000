# Host tests of the CAN layer (no kernel CAN needed), the fuzz target and the
# VM hardware-in-loop test (label vm).
add_executable(test_can test_mitcan.cc test_rtc_can.cc)
target_link_libraries(test_can PRIVATE rtc_can GTest::gtest_main)
add_test(NAME can_host COMMAND test_can)
set_tests_properties(can_host PROPERTIES LABELS "can" TIMEOUT 120)
