# BOOTSTRAP gaits (not optimised): a walkable library from the controller's own leg IK
# (rtc_kin), for bringing up a new model before offline_opt has solved one.
add_library(cosmos_bootstrap_gaits STATIC bootstrap_gaits.cpp)
target_include_directories(cosmos_bootstrap_gaits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cosmos_bootstrap_gaits PUBLIC cosmos_gaitlib_writer rtc_kin)

add_executable(bootstrap_gaits bootstrap_gaits_main.cpp)
target_compile_definitions(bootstrap_gaits PRIVATE COSMOS_SOURCE_DIR="${COSMOS_SOURCE_DIR}")
target_link_libraries(bootstrap_gaits PRIVATE cosmos_bootstrap_gaits)
