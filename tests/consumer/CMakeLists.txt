# A consumer of the installed Cosmos libraries, built out of tree against
# `cmake --install build --prefix P` (tests/consumer/run.sh; never add_subdirectory'd):
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=P && cmake --build B && B/cosmos_consumer
cmake_minimum_required(VERSION 3.20)
project(cosmos_consumer LANGUAGES C)
find_package(cosmos 0.1 REQUIRED)
add_executable(cosmos_consumer consumer.c)
target_link_libraries(cosmos_consumer PRIVATE cosmos::rtc_core cosmos::rtc_velest cosmos::rtc_can
                      cosmos::cosmos_lcm_c)
