# One folder of tests per part; ctest runs them all. tests/consumer is a separate project
# built against the installed tree (cmake/Install.cmake registers its test).

# A test standing in for one whose tool is missing here: it prints REASON and exits CODE
# (1: fails loudly; 77: skips, with SKIP_RETURN_CODE 77).
function(cosmos_unavailable_test name code reason)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/unavailable.py
                                ${code} "${reason}")
endfunction()

file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${_test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT d MATCHES "/consumer$")
    add_subdirectory(${d})
  endif()
endforeach()
