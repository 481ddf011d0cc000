# Runs EXE CFG --out OUT; passes iff it exits 0 and report.json says converged with an
# unscaled violation <= 1e-6.
execute_process(COMMAND ${EXE} ${CFG} --out ${OUT} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "offline_opt exited ${rc}: ${err}")
endif()
file(READ ${OUT}/report.json rep)
string(JSON conv GET "${rep}" gaits 0 converged)
string(JSON viol GET "${rep}" gaits 0 max_constraint_violation)
string(JSON status GET "${rep}" gaits 0 status)
if(NOT conv OR NOT status STREQUAL "Solve_Succeeded" OR viol GREATER 1e-6)
  message(FATAL_ERROR "not converged: ${status}, violation ${viol}")
endif()
message(STATUS "solved: ${status}, violation ${viol}")
