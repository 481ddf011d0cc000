# offline_opt NLP: the paper's gait optimisation on Ipopt, and the offline_opt program.
find_package(nlohmann_json 3 QUIET)
if(NOT TARGET nlohmann_json::nlohmann_json)
  cosmos_missing("nlohmann/json" "nlohmann-json3-dev")
endif()

add_library(cosmos_opt_nlp STATIC
  lgl.cpp transcription.cpp nlp.cpp ipopt_adapter.cpp config.cpp robot.cpp
  gait_problem.cpp guess.cpp solution.cpp)
target_include_directories(cosmos_opt_nlp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmos_opt_nlp PUBLIC cosmos_dyn cosmos_ipopt Eigen3::Eigen
  mujoco::mujoco nlohmann_json::nlohmann_json)
target_compile_options(cosmos_opt_nlp PRIVATE -Wall -Wextra)
find_package(Threads REQUIRED)  # Problem::set_threads (parallel Jacobian and Hessian)
target_link_libraries(cosmos_opt_nlp PUBLIC Threads::Threads)
# Ipopt 3.11 headers have many unused parameters.
set_source_files_properties(ipopt_adapter.cpp PROPERTIES COMPILE_OPTIONS -Wno-unused-parameter)

add_executable(offline_opt main.cpp run.cpp)
target_link_libraries(offline_opt PRIVATE cosmos_opt_nlp)
# Header export needs the writer from tools/gaitlib_gen (implemented on the ctl branch).
if(TARGET cosmos_gaitlib_writer)
  target_sources(offline_opt PRIVATE export.cpp)
  target_link_libraries(offline_opt PRIVATE cosmos_gaitlib_writer)
  target_compile_definitions(offline_opt PRIVATE COSMOS_HAVE_GAITLIB_WRITER=1)
else()
  message(STATUS "offline_opt: no cosmos_gaitlib_writer target: header export disabled")
endif()
