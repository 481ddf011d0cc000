# The model in MuJoCo's viewer (Debian libmujoco-samples) and the replay tools' --view
# window, under Xvfb (under_xvfb.sh); SKIP (77) with the reason where they cannot run.
set(_x ${CMAKE_CURRENT_SOURCE_DIR}/under_xvfb.sh)
set(_o ${CMAKE_CURRENT_BINARY_DIR})

# simulate shows a model's load error in its window rather than exiting: compile it first.
find_program(MUJOCO_COMPILE mujoco-compile)
if(MUJOCO_COMPILE)
  add_test(NAME viewer.model_compiles
           COMMAND ${MUJOCO_COMPILE} ${COSMOS_MODEL_DIR}/cosmos.xml ${_o}/cosmos.mjb)
else()
  cosmos_unavailable_test(viewer.model_compiles 77 "SKIPPED: mujoco-compile missing (libmujoco-samples)")
endif()
add_test(NAME viewer.simulate_opens_model
         COMMAND ${_x} --running 6 ${_o}/simulate -- mujoco-simulate ${COSMOS_MODEL_DIR}/cosmos.xml)
# An optimised gait played in the window (1.3 s of gait; software OpenGL takes ~15 s to start
# on the loaded CI machine).
add_test(NAME viewer.gait_video_view
         COMMAND ${_x} --exits 90 ${_o}/gait_view -- $<TARGET_FILE:gait_video>
                 ${COSMOS_SOURCE_DIR}/offline_opt/results/library/level_1.00.json --view --size 480x360)
set_tests_properties(viewer.model_compiles viewer.simulate_opens_model viewer.gait_video_view
                     PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
