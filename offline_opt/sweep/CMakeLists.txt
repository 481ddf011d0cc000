# cosmos_sweep (a Python 3 orchestrator, nothing to compile) finds the programs it runs
# through this file, so no path inside the build tree is hard-coded in the script.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/tools.json CONTENT
"{\"offline_opt\": \"$<TARGET_FILE:offline_opt>\", \"gaitlib_dump\": \"$<TARGET_FILE:gaitlib_dump>\"}\n")
