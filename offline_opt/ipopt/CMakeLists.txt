# The Ipopt binding of the NLP framework: solve, polish, option checks.
add_library(cosmos_opt_ipopt STATIC ipopt_adapter.cpp)
target_include_directories(cosmos_opt_ipopt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmos_opt_ipopt PUBLIC cosmos_opt_nlp cosmos_ipopt)
# Ipopt 3.11 headers have many unused parameters.
target_compile_options(cosmos_opt_ipopt PRIVATE -Wall -Wextra -Wno-unused-parameter)
