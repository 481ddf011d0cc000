# The model in MuJoCo's viewer (Debian libmujoco-samples) under Xvfb (under_xvfb.sh);
# SKIP (77) with the reason where it cannot run.
set(_x ${CMAKE_CURRENT_SOURCE_DIR}/under_xvfb.sh)
set(_o ${CMAKE_CURRENT_BINARY_DIR})

# simulate shows a model's load error in its window rather than exiting: compile it first.
find_program(MUJOCO_COMPILE mujoco-compile)
if(MUJOCO_COMPILE)
  add_test(NAME viewer.model_compiles
           COMMAND ${MUJOCO_COMPILE} ${COSMOS_MODEL_DIR}/cosmos.xml ${_o}/cosmos.mjb)
else()
  add_test(NAME viewer.model_compiles
           COMMAND sh -c "echo 'SKIPPED: mujoco-compile missing (libmujoco-samples)'; exit 77")
endif()
add_test(NAME viewer.simulate_opens_model
         COMMAND ${_x} --running 6 ${_o}/simulate -- mujoco-simulate ${COSMOS_MODEL_DIR}/cosmos.xml)
set_tests_properties(viewer.model_compiles viewer.simulate_opens_model PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
