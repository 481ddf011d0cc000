# offline_opt: rigid-body dynamics library (dynamics/) and the gait NLP (nlp/).
add_subdirectory(dynamics)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/nlp/CMakeLists.txt)
  add_subdirectory(nlp)
endif()
# Sweeps (Python orchestrator): the paths of the programs it runs.
add_subdirectory(sweep)
