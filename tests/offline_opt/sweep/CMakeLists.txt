# cosmos_sweep (offline_opt/sweep): unit tests of its pure logic (plan, names, ETA, bad
# specs checked against the real offline_opt's config keys, the header -> JSONL conversion
# against the real gaitlib_dump), and a real one-node
# Slurm cluster (Debian's munge/slurmctld/slurmd) running the same small sweep as the local
# pool (2 chains x 3 gaits of the 1-step, 5-node problem). The Slurm test is skipped
# (exit 77, the reason printed) only when slurmctld cannot start.
set(_sweep ${COSMOS_SOURCE_DIR}/offline_opt/sweep/cosmos_sweep)
configure_file(small_sweep.json.in ${CMAKE_CURRENT_BINARY_DIR}/small_sweep.json @ONLY)
add_test(NAME offline_opt_sweep_logic
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_sweep_logic.py)
set_tests_properties(offline_opt_sweep_logic PROPERTIES TIMEOUT 120 ENVIRONMENT
  "COSMOS_SWEEP=${_sweep};COSMOS_OFFLINE_OPT=$<TARGET_FILE:offline_opt>;GAITLIB_DUMP=$<TARGET_FILE:gaitlib_dump>;COSMOS_MODEL_DIR=${COSMOS_MODEL_DIR};COSMOS_HEADER=${RTC_GAITLIB_HEADER}")
add_test(NAME offline_opt_sweep_slurm_matches_local
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.py --sweep ${_sweep}
          --spec ${CMAKE_CURRENT_BINARY_DIR}/small_sweep.json --offline-opt $<TARGET_FILE:offline_opt>
          --expect-converged 6)
# Uses both cores for ~1 min; the daemons bind their own ports and munge socket.
set_tests_properties(offline_opt_sweep_slurm_matches_local PROPERTIES TIMEOUT 300
  SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)

# Failing gaits through the real offline_opt (a variant it rejects, exit 2): reported, the
# other chain finishes, exit 1. ~15 s.
configure_file(failed_gait_spec.json.in ${CMAKE_CURRENT_BINARY_DIR}/failed_gait_spec.json @ONLY)
add_test(NAME offline_opt_sweep_reports_failed_gaits
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/failed_gait_test.py ${_sweep}
          ${CMAKE_CURRENT_BINARY_DIR}/failed_gait_spec.json $<TARGET_FILE:offline_opt>
          ${CMAKE_CURRENT_BINARY_DIR}/failed_gait_out)
set_tests_properties(offline_opt_sweep_reports_failed_gaits PROPERTIES TIMEOUT 300)
