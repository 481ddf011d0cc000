# Runs rtc_sim_loop (EXE) twice per case and fails unless the two outputs, the summary and
# the digest of every tick's command, are byte-identical: the in-process loop has no
# clock, thread or random input, so any difference is state the core carries by accident.
# Case 1 (scenarios/level_walk.json's profile, with the estimator) and a Case 2 style walk
# 0.2 m/s up 5 degrees.
set(cases "--case1 --estimator --digest"
          "--slope 5 --stand 1 --step 3 --walk 8 --v 0.2 --estimator --digest")
foreach(shown IN LISTS cases)
  separate_arguments(argv UNIX_COMMAND "${shown}")
  foreach(run 1 2)
    execute_process(COMMAND ${EXE} ${argv} RESULT_VARIABLE rc OUTPUT_VARIABLE out${run}
                    ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "rtc_sim_loop ${shown}: exit ${rc}\n${err}")
    endif()
    if(NOT out${run} MATCHES "command digest [0-9a-f]+")
      message(FATAL_ERROR "rtc_sim_loop ${shown}: no command digest in\n${out${run}}")
    endif()
  endforeach()
  if(NOT out1 STREQUAL out2)
    message(FATAL_ERROR "rtc_sim_loop ${shown}: two runs differ\n--- run 1\n${out1}--- run 2\n${out2}")
  endif()
  message(STATUS "rtc_sim_loop ${shown}: two runs byte-identical\n${out1}")
endforeach()
