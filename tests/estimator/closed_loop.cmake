# One closed-loop estimator case: the scenario runner (RUNNER SCEN --out OUT --build BUILD
# --port PORT, no video or figures), then velocity_accuracy.py SCEN OUT --check on its
# output. Fails with the first step's exit code if that step fails. Each child gets an
# argv (execute_process, no shell), so a path with a quote in it just works.
execute_process(COMMAND /usr/bin/python3 ${RUNNER} ${SCEN} --out ${OUT} --build ${BUILD}
                        --port ${PORT} --no-video --no-figures --quiet
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "run_scenario.py ${SCEN}: exit ${rc}")
endif()
execute_process(COMMAND /usr/bin/python3 ${CHECK} ${SCEN} ${OUT} --build ${BUILD} --check
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "velocity_accuracy.py --check ${SCEN}: exit ${rc}")
endif()
