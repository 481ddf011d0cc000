# `--help` prints usage on stdout and exits 0 on every program and script outside
# offline_opt/ (the scripts are globbed by check_help.py, so new ones are covered); a bad
# flag exits 2 with one line (offline_opt's own: tests/offline_opt).
set(_progs rt_control sim_bridge scn_logger gaitlib_dump rtc_sim_loop pd_hold null_cmd
    sim_bench rtc_bench mit_motor_emu bench_can rtc_inekf_bench bootstrap_gaits
    lcmlog_replay gait_video mitcan_frames)
set(_files)
foreach(p ${_progs})
  list(APPEND _files $<TARGET_FILE:${p}>)
endforeach()
add_test(NAME help.all COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_help.py
         ${COSMOS_SOURCE_DIR} ${_files})
set_tests_properties(help.all PROPERTIES TIMEOUT 120)
# A bad flag on the same programs and scripts: exit 2, one stderr line naming it.
add_test(NAME help.bad_flag COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_help.py
         --bad-flag ${COSMOS_SOURCE_DIR} ${_files})
set_tests_properties(help.bad_flag PROPERTIES TIMEOUT 120)
# The scripts' other argument forms: extra or misplaced arguments refused (exit 2), the
# documented forms accepted (they stop at a stub; nothing is installed or built).
add_test(NAME help.bad_flag_script_args COMMAND /usr/bin/python3
         ${CMAKE_CURRENT_SOURCE_DIR}/check_script_args.py ${COSMOS_SOURCE_DIR})
set_tests_properties(help.bad_flag_script_args PROPERTIES TIMEOUT 120)
