# The gait library: the contract between offline_opt (which writes it) and rt_control
# (which plays it). Its C types and the committed generated header (include/), the C
# accessors (src/), the C++ writer with the model hash (writer/) and the JSON dump (dump/).

# C, firmware: the types and the compiled-in library. The build fails if the header's
# model hash does not match models/cosmos.xml and the files it includes.
add_library(rtc_gaitlib_types INTERFACE)
target_include_directories(rtc_gaitlib_types INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:include/cosmos>)

# COSMOS_GAITLIB_HEADER builds another library (a re-solve, an ablation) into this tree
# instead of the committed one, so that a second build tree can walk it
# (tools/scenario/library_closed_loop.py); the file must be named cosmos_gaitlib.h.
set(COSMOS_GAITLIB_HEADER "" CACHE FILEPATH
    "gait library header to compile in instead of gaitlib/include/cosmos_gaitlib.h")
set(RTC_GAITLIB_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/gaitlib.c CACHE INTERNAL "")
set(RTC_GAITLIB_HEADER ${CMAKE_CURRENT_SOURCE_DIR}/include/cosmos_gaitlib.h CACHE INTERNAL "")
if(COSMOS_GAITLIB_HEADER)
  get_filename_component(_hdr_name ${COSMOS_GAITLIB_HEADER} NAME)
  if(NOT EXISTS ${COSMOS_GAITLIB_HEADER} OR NOT _hdr_name STREQUAL "cosmos_gaitlib.h")
    message(FATAL_ERROR "COSMOS_GAITLIB_HEADER must name an existing cosmos_gaitlib.h: ${COSMOS_GAITLIB_HEADER}")
  endif()
  set(RTC_GAITLIB_HEADER ${COSMOS_GAITLIB_HEADER} CACHE INTERNAL "")
endif()
add_library(rtc_gaitlib STATIC ${RTC_GAITLIB_SOURCES})
target_link_libraries(rtc_gaitlib PUBLIC rtc_gaitlib_types)
if(COSMOS_GAITLIB_HEADER)
  get_filename_component(_hdr_dir ${COSMOS_GAITLIB_HEADER} DIRECTORY)
  target_include_directories(rtc_gaitlib BEFORE PRIVATE ${_hdr_dir})
endif()
target_compile_options(rtc_gaitlib PRIVATE -Wall -Wextra)
set_target_properties(rtc_gaitlib PROPERTIES POSITION_INDEPENDENT_CODE ON)

file(GLOB _model_files ${COSMOS_MODEL_DIR}/*.xml)
set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/model_hash.ok)
add_custom_command(
  OUTPUT ${_stamp}
  COMMAND ${CMAKE_COMMAND} -DMODEL=${COSMOS_MODEL_DIR}/cosmos.xml
          -DHEADER=${RTC_GAITLIB_HEADER} -DSTAMP=${_stamp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_model_hash.cmake
  DEPENDS ${_model_files} ${RTC_GAITLIB_HEADER} ${CMAKE_CURRENT_SOURCE_DIR}/check_model_hash.cmake
  COMMENT "Checking the gait library's model hash against models/cosmos.xml")
add_custom_target(rtc_gaitlib_hash_check ALL DEPENDS ${_stamp})
add_dependencies(rtc_gaitlib rtc_gaitlib_hash_check)

# C++, host: cosmos::write_file_atomic and commit_file_atomic, on their own so that writers
# outside the gait library (sim_bridge) take them without MuJoCo's model hash.
add_library(cosmos_atomic_write STATIC writer/atomic_write.cpp)
target_include_directories(cosmos_atomic_write PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/writer)

# C++, host: cosmos::write_gaitlib_header and cosmos::model_hash.
add_library(cosmos_gaitlib_writer STATIC writer/gaitlib_writer.cpp writer/sha256.cpp)
target_include_directories(cosmos_gaitlib_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/writer)
target_link_libraries(cosmos_gaitlib_writer PUBLIC cosmos_atomic_write mujoco::mujoco)

# The compiled-in library as JSON: the scenario tools compare the simulation with exactly
# the gait the controller looks up (Figs. 13-15).
add_executable(gaitlib_dump dump/gaitlib_dump.c)
target_link_libraries(gaitlib_dump PRIVATE rtc_gaitlib)
if(COSMOS_GAITLIB_HEADER)
  target_include_directories(gaitlib_dump BEFORE PRIVATE ${_hdr_dir})
endif()
target_compile_options(gaitlib_dump PRIVATE -Wall -Wextra)
