# Gait-library writer (the contract with offline_opt) and the BOOTSTRAP gait generator.
add_library(cosmos_gaitlib_writer STATIC gaitlib_writer.cpp sha256.cpp)
target_include_directories(cosmos_gaitlib_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmos_gaitlib_writer PUBLIC mujoco::mujoco)

# Bootstrap gaits use the controller's own leg IK (rtc_kin: no generated header needed).
add_library(cosmos_bootstrap_gaits STATIC bootstrap_gaits.cpp)
target_link_libraries(cosmos_bootstrap_gaits PUBLIC cosmos_gaitlib_writer rtc_kin)

add_executable(gaitlib_gen gaitlib_gen_main.cpp)
target_compile_definitions(gaitlib_gen PRIVATE COSMOS_SOURCE_DIR="${COSMOS_SOURCE_DIR}")
target_link_libraries(gaitlib_gen PRIVATE cosmos_bootstrap_gaits)
