# sim_bridge: MuJoCo 2.2.2 hosting the Cosmos biped over LCM (README.md), its commanders
# (tools/) and its benchmark (bench/). See docs/CONVENTIONS.md for channels and lockstep.
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL QUIET COMPONENTS OpenGL EGL)
if(NOT TARGET OpenGL::EGL)
  cosmos_missing("EGL" "libegl-dev")
endif()
if(NOT TARGET OpenGL::OpenGL)
  cosmos_missing("OpenGL (libOpenGL)" "libgl-dev")
endif()
find_program(FFMPEG_EXECUTABLE ffmpeg)
find_program(FFPROBE_EXECUTABLE ffprobe)

# The default model (simb::default_model_path): in the build tree the source tree's; an
# installed program's is PREFIX/share/cosmos/models/cosmos.xml, compiled in relative to
# PREFIX/bin so that the install can be moved (absolute if the data folder is).
set(SIM_BRIDGE_DEFAULT_MODEL "${COSMOS_MODEL_DIR}/cosmos.xml")
if(IS_ABSOLUTE "${COSMOS_INSTALL_DATADIR}")
  set(SIM_BRIDGE_INSTALLED_MODEL "${COSMOS_INSTALL_DATADIR}/models/cosmos.xml")
else()
  file(RELATIVE_PATH SIM_BRIDGE_INSTALLED_MODEL ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_PREFIX}/${COSMOS_INSTALL_DATADIR}/models/cosmos.xml)
endif()

add_library(sim_lcm_quiet STATIC src/lcm_quiet.cpp)
target_include_directories(sim_lcm_quiet PUBLIC src)
target_link_libraries(sim_lcm_quiet PUBLIC cosmos_lcm)

add_library(sim_bridge_core STATIC
  src/options.cpp src/cmd_check.cpp src/world.cpp src/summary.cpp src/renderer.cpp
  src/bridge.cpp src/can_motors.cpp)
target_include_directories(sim_bridge_core PUBLIC src)
target_compile_definitions(sim_bridge_core PRIVATE
  COSMOS_DEFAULT_MODEL="${SIM_BRIDGE_DEFAULT_MODEL}"
  COSMOS_INSTALLED_MODEL="${SIM_BRIDGE_INSTALLED_MODEL}")
target_compile_options(sim_bridge_core PRIVATE -Wall -Wextra)
target_link_libraries(sim_bridge_core PUBLIC mujoco::mujoco cosmos_lcm_c cosmos_lcm sim_lcm_quiet lcm_local rtc_can
  OpenGL::EGL OpenGL::OpenGL PRIVATE cosmos_atomic_write)

add_executable(sim_bridge src/main.cpp)
target_link_libraries(sim_bridge PRIVATE sim_bridge_core)

add_library(sim_commander STATIC tools/commander.cpp)
target_include_directories(sim_commander PUBLIC tools src)
target_compile_options(sim_commander PRIVATE -Wall -Wextra)
target_link_libraries(sim_commander PUBLIC cosmos_lcm_c cosmos_lcm sim_lcm_quiet)

add_executable(pd_hold tools/pd_hold.cpp)
target_compile_definitions(pd_hold PRIVATE COSMOS_DEFAULT_MODEL="${SIM_BRIDGE_DEFAULT_MODEL}")
target_link_libraries(pd_hold PRIVATE sim_commander mujoco::mujoco)

add_executable(null_cmd tools/null_cmd.cpp)
target_link_libraries(null_cmd PRIVATE sim_commander)

add_executable(sim_bench bench/sim_bench.cpp)
target_compile_definitions(sim_bench PRIVATE
  SIM_BRIDGE_EXE="$<TARGET_FILE:sim_bridge>"
  NULL_CMD_EXE="$<TARGET_FILE:null_cmd>")
target_link_libraries(sim_bench PRIVATE sim_bridge_core)
add_dependencies(sim_bench sim_bridge null_cmd)

# The controller and MuJoCo in one process, stepped together (no LCM): the harness of the
# closed-loop tests and the rtc_sim_loop tuning tool.
add_subdirectory(inproc)
# An optimised step played open loop in MuJoCo: how far the two models disagree.
add_subdirectory(openloop)
# Videos of recorded runs (lcmlog_replay) and of optimised gaits (gait_video).
add_subdirectory(replay)
