# Finds every dependency. A missing one stops configuration with one line
# naming the Debian package that provides it (scripts/setup.sh installs all).

function(cosmos_missing what debpkg)
  message(FATAL_ERROR "cosmos: ${what} not found: install the Debian package '${debpkg}' (or run scripts/setup.sh)")
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  cosmos_missing("Eigen3" "libeigen3-dev")
endif()

# MuJoCo's exported target lists /usr/include/libqhull_r as an include directory.
if(NOT EXISTS /usr/include/libqhull_r)
  cosmos_missing("qhull headers (needed by MuJoCo's CMake target)" "libqhull-dev")
endif()
find_package(mujoco QUIET)
if(NOT TARGET mujoco::mujoco)
  cosmos_missing("MuJoCo 2.2" "libmujoco-dev")
endif()

# Ipopt: 3.11 keeps its headers in coin/, 3.13+ in coin-or/.
find_path(IPOPT_INCLUDE_DIR NAMES IpTNLP.hpp PATH_SUFFIXES coin coin-or)
find_library(IPOPT_LIBRARY NAMES ipopt)
if(NOT IPOPT_INCLUDE_DIR OR NOT IPOPT_LIBRARY)
  cosmos_missing("Ipopt" "coinor-libipopt-dev")
endif()
add_library(cosmos_ipopt INTERFACE)
target_include_directories(cosmos_ipopt INTERFACE ${IPOPT_INCLUDE_DIR})
target_link_libraries(cosmos_ipopt INTERFACE ${IPOPT_LIBRARY})
# 3.11's headers test HAVE_CSTDDEF/HAVE_CMATH to pick their includes.
target_compile_definitions(cosmos_ipopt INTERFACE HAVE_CSTDDEF HAVE_CMATH)

# LCM: lcm.pc wants glib's .pc files, so link -llcm directly.
find_path(LCM_INCLUDE_DIR NAMES lcm/lcm.h)
find_library(LCM_LIBRARY NAMES lcm)
if(NOT LCM_INCLUDE_DIR OR NOT LCM_LIBRARY)
  cosmos_missing("LCM" "liblcm-dev")
endif()
add_library(cosmos_lcm INTERFACE)
target_include_directories(cosmos_lcm INTERFACE ${LCM_INCLUDE_DIR})
target_link_libraries(cosmos_lcm INTERFACE ${LCM_LIBRARY})

find_program(LCM_GEN lcm-gen)
if(NOT LCM_GEN)
  cosmos_missing("lcm-gen" "liblcm-bin")
endif()
find_program(LCM_LOGGER lcm-logger)
if(NOT LCM_LOGGER)
  cosmos_missing("lcm-logger" "liblcm-bin")
endif()

find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)
if(NOT LCM_JAR)
  cosmos_missing("lcm.jar" "liblcm-java")
endif()
find_package(Java COMPONENTS Development QUIET)
if(NOT Java_JAVAC_EXECUTABLE OR NOT Java_JAR_EXECUTABLE)
  cosmos_missing("javac/jar" "default-jdk-headless")
endif()

find_package(GTest QUIET)
if(NOT TARGET GTest::gtest_main)
  cosmos_missing("GoogleTest" "libgtest-dev")
endif()

find_package(Threads REQUIRED)
