# One folder of tests per part; ctest runs them all. tests/consumer is a separate project
# built against the installed tree (cmake/Install.cmake registers its test).
file(GLOB _test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${_test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt AND NOT d MATCHES "/consumer$")
    add_subdirectory(${d})
  endif()
endforeach()
