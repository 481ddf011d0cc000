# The gait library: writer contract, model-hash check, provenance of the committed header.
add_executable(test_gaitlib_writer test_gaitlib_writer.cpp)
target_compile_definitions(test_gaitlib_writer PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}"
  COSMOS_SOURCE_DIR="${COSMOS_SOURCE_DIR}" CMAKE_BIN="${CMAKE_COMMAND}")
target_link_libraries(test_gaitlib_writer PRIVATE cosmos_bootstrap_gaits rtc_gaitlib GTest::gtest_main)
add_test(NAME gaitlib.test_gaitlib_writer COMMAND test_gaitlib_writer)

# The atomic writer behind the header, offline_opt's and sim_bridge's outputs (fsync of file
# and folder).
add_executable(test_atomic_write test_atomic_write.cpp)
target_link_libraries(test_atomic_write PRIVATE cosmos_atomic_write GTest::gtest_main ${CMAKE_DL_LIBS})
add_test(NAME gaitlib.test_atomic_write COMMAND test_atomic_write)
