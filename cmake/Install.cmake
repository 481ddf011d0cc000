# `cmake --install build --prefix P`: the C libraries and their headers, the generated LCM
# C types, the programs, the models and the gait library, with a CMake package config
# (find_package(cosmos): cosmos::rtc_core ...) and a pkg-config file (cosmos.pc).
# Included at the end of the top-level CMakeLists.txt, so install(TARGETS) can name the
# targets of every subdirectory (offline_opt included) without editing their folders.
# The COSMOS_INSTALL_*DIR folders are set in the top-level CMakeLists.txt.
include(CMakePackageConfigHelpers)

# Static libraries in link order (a library before what it needs): cosmos.pc uses it.
set(COSMOS_EXPORTED_LIBS rtc_velest rtc_estimator rtc_core rtc_kin rtc_gaitlib
    rtc_can rtc_mitcan cosmos_lcm_c)
install(TARGETS ${COSMOS_EXPORTED_LIBS} rtc_gaitlib_types cosmos_lcm
        EXPORT cosmosTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT cosmosTargets NAMESPACE cosmos:: DESTINATION ${COSMOS_INSTALL_CMAKEDIR})

# Public headers, all under include/cosmos (one -I for every library).
install(DIRECTORY ${COSMOS_SOURCE_DIR}/rt_control/core/include/rtc
        DESTINATION ${COSMOS_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${COSMOS_SOURCE_DIR}/gaitlib/include/rtc_gaitlib_types.h
              ${COSMOS_SOURCE_DIR}/gaitlib/include/rtc_gaitlib.h
              ${COSMOS_SOURCE_DIR}/gaitlib/include/cosmos_gaitlib.h
              ${COSMOS_SOURCE_DIR}/rt_control/estimator/rtc_inekf.h
              ${COSMOS_SOURCE_DIR}/rt_control/estimator/rtc_inekf_contact.h
              ${COSMOS_SOURCE_DIR}/rt_control/estimator/rtc_inekf_kinvel.h
              ${COSMOS_SOURCE_DIR}/rt_control/estimator/rtc_velest.h
              ${COSMOS_SOURCE_DIR}/rt_control/can/include/mitcan.h
              ${COSMOS_SOURCE_DIR}/rt_control/can/include/rtc_can.h
        DESTINATION ${COSMOS_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_BINARY_DIR}/lcm_types/c/
        DESTINATION ${COSMOS_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "cosmos_*.h")
install(DIRECTORY ${COSMOS_SOURCE_DIR}/lcm_types/ DESTINATION ${COSMOS_INSTALL_DATADIR}/lcm_types
        FILES_MATCHING PATTERN "*.lcm")

# Programs.
install(TARGETS rt_control sim_bridge offline_opt gaitlib_dump
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Data: the MJCF models and the gait library (the optimiser's solutions and report).
install(DIRECTORY ${COSMOS_MODEL_DIR}/ DESTINATION ${COSMOS_INSTALL_DATADIR}/models
        FILES_MATCHING PATTERN "*.xml")
install(DIRECTORY ${COSMOS_SOURCE_DIR}/offline_opt/results/library/
        DESTINATION ${COSMOS_INSTALL_DATADIR}/gaitlib FILES_MATCHING PATTERN "*.json")

# find_package(cosmos)
configure_package_config_file(${COSMOS_SOURCE_DIR}/cmake/cosmosConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cosmosConfig.cmake INSTALL_DESTINATION ${COSMOS_INSTALL_CMAKEDIR}
  PATH_VARS COSMOS_INSTALL_INCLUDEDIR COSMOS_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cosmosConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cosmosConfig.cmake ${CMAKE_BINARY_DIR}/cosmosConfigVersion.cmake
        DESTINATION ${COSMOS_INSTALL_CMAKEDIR})

# pkg-config: `cc $(pkg-config --cflags --libs cosmos) ...` (libraries in link order).
set(COSMOS_PC_LIBS "")
foreach(l ${COSMOS_EXPORTED_LIBS})
  string(APPEND COSMOS_PC_LIBS " -l${l}")
endforeach()
file(RELATIVE_PATH COSMOS_PC_PREFIX_REL /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(${COSMOS_SOURCE_DIR}/cmake/cosmos.pc.in ${CMAKE_BINARY_DIR}/cosmos.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/cosmos.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# CI: install into a temporary prefix and build and run tests/consumer against it (~10 s).
add_test(NAME install.consumer
         COMMAND ${COSMOS_SOURCE_DIR}/tests/consumer/run.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_BINARY_DIR}/tests/consumer_work)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 120)
