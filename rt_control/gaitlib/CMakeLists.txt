# The committed generated gait library. The build fails if its model hash does not match
# models/cosmos.xml and the files it includes.
add_library(rtc_gaitlib INTERFACE)
target_include_directories(rtc_gaitlib INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

file(GLOB _model_files ${COSMOS_MODEL_DIR}/*.xml)
set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/model_hash.ok)
add_custom_command(
  OUTPUT ${_stamp}
  COMMAND ${CMAKE_COMMAND} -DMODEL=${COSMOS_MODEL_DIR}/cosmos.xml
          -DHEADER=${CMAKE_CURRENT_SOURCE_DIR}/cosmos_gaitlib.h -DSTAMP=${_stamp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_model_hash.cmake
  DEPENDS ${_model_files} ${CMAKE_CURRENT_SOURCE_DIR}/cosmos_gaitlib.h
          ${CMAKE_CURRENT_SOURCE_DIR}/check_model_hash.cmake
  COMMENT "Checking the gait library's model hash against models/cosmos.xml")
add_custom_target(rtc_gaitlib_hash_check ALL DEPENDS ${_stamp})
add_dependencies(rtc_gaitlib rtc_gaitlib_hash_check)
