# The NLP framework: variable sets, constraint sets (dense autodiff blocks, linear rows,
# collocation defects), cost terms, the LGL / Hermite-Simpson transcriptions, and problems
# re-posed over fewer variables by substitution (substitution.hpp).
add_library(cosmos_opt_nlp STATIC lgl.cpp transcription.cpp nlp.cpp substitution.cpp)
target_include_directories(cosmos_opt_nlp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)  # Problem::set_threads (parallel Jacobian and Hessian)
target_link_libraries(cosmos_opt_nlp PUBLIC cosmos_dyn Eigen3::Eigen Threads::Threads)
target_compile_options(cosmos_opt_nlp PRIVATE -Wall -Wextra)
