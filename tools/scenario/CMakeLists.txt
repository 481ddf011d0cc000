# Scenario runner (Python) and its LCM logger (C: LCM's default queue drops under load).
add_executable(scn_logger scn_logger.c)
target_link_libraries(scn_logger PRIVATE cosmos_lcm)
target_compile_options(scn_logger PRIVATE -Wall -Wextra)
