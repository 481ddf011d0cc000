# Scenario runner (Python) and its LCM logger (C: LCM's default queue drops under load).
add_executable(scn_logger scn_logger.c)
target_link_libraries(scn_logger PRIVATE cosmos_lcm)
target_compile_options(scn_logger PRIVATE -Wall -Wextra)
# The compiled-in gait library as JSON (the gait the controller looks up, for Fig. 13-15).
add_executable(gaitlib_dump gaitlib_dump.c)
target_link_libraries(gaitlib_dump PRIVATE rtc_gaitlib)
target_compile_options(gaitlib_dump PRIVATE -Wall -Wextra)
