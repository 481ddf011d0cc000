# Model facts asserted from the loaded mjModel (models/cosmos.xml, models/cosmos_opt.xml).
add_executable(test_model_facts test_model_facts.cpp)
target_compile_definitions(test_model_facts PRIVATE COSMOS_MODEL_DIR="${COSMOS_MODEL_DIR}")
target_link_libraries(test_model_facts PRIVATE mujoco::mujoco GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(test_model_facts TEST_PREFIX "model.")
