# The source-address filter both daemons put on their LCM sockets (lcm_local.h).
add_library(lcm_local STATIC lcm_local.c)
target_include_directories(lcm_local PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(lcm_local PRIVATE -Wall -Wextra)
set_target_properties(lcm_local PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(lcm_local PUBLIC ${CMAKE_DL_LIBS})
