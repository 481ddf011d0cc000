# Cosmos biped stack: offline gait optimiser, firmware-style controller,
# MuJoCo-hosted simulated robot and SocketCAN motor layer.
cmake_minimum_required(VERSION 3.20)
project(cosmos VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

set(COSMOS_MODEL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/models)
set(COSMOS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

include(cmake/CosmosDeps.cmake)
enable_testing()

# Where `cmake --install` puts things (cmake/Install.cmake). Set before the parts, as
# sim_bridge finds its installed model relative to its installed executable.
include(GNUInstallDirs)
set(COSMOS_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/cosmos)
set(COSMOS_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cosmos)
set(COSMOS_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/cosmos)

# Each part is its own folder with its own CMakeLists.txt.
add_subdirectory(lcm_types)
add_subdirectory(gaitlib)
add_subdirectory(tools)
add_subdirectory(rt_control)
add_subdirectory(sim_bridge)
add_subdirectory(offline_opt)
add_subdirectory(tests)

# Install rules and the installed-tree consumer test (tests/consumer).
include(cmake/Install.cmake)
