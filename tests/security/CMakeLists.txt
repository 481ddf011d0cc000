# Security tests (issue 15): the attack suite against real processes over real udpm LCM
# (attacks.py, one test per attack, ports 7960-7979), the network-isolation test across
# two network namespaces (netns_isolation.sh, root; skipped loudly with its reason if
# `ip netns` is not permitted), the source filter's loopback cases (lcm_local_loopback.sh),
# and fuzz targets, each run for a bounded time: libFuzzer
# for the validation behind the LCM decoders of every message the daemons read and for
# offline_opt's config loader, a mutation fuzzer for the scenario loader.
set(_py /usr/bin/python3)
set(_attacks garbled_cmd replay_state forged_tilt seq_jump nonfinite_state huge_torque_race
    huge_torque_race_realtime
    nan_and_stale_cmd bad_request estop_reset_walk out_path_injection)
set(_port 7960)
foreach(a ${_attacks})
  add_test(NAME security.attack.${a}
    COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/attacks.py ${CMAKE_BINARY_DIR} ${_port} ${a})
  set_tests_properties(security.attack.${a} PROPERTIES LABELS "security" TIMEOUT 180
                       SKIP_RETURN_CODE 77)
  math(EXPR _port "${_port} + 1")
endforeach()
# Its daemons run free at 1 kHz and must answer each STATE within the period: a compile or
# a solve beside it on the 2 cores starves them (2,079 of 3,000 periods answered in CI).
set_tests_properties(security.attack.huge_torque_race_realtime PROPERTIES RUN_SERIAL TRUE)
add_test(NAME security.netns_isolation
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_isolation.sh ${CMAKE_BINARY_DIR} 7978)
set_tests_properties(security.netns_isolation PROPERTIES LABELS "security" TIMEOUT 120
                     SKIP_RETURN_CODE 77)
# The source filter where looped multicast carries source 0.0.0.0 (no IPv4 address but lo's:
# the CAN test VM, a fresh namespace), and 0.0.0.0 broadcasts from another namespace
# (lcm_local_loopback.sh, root; skipped loudly if `ip netns` is not permitted).
add_executable(lcm_local_check lcm_local_check.c)
target_link_libraries(lcm_local_check PRIVATE lcm_local cosmos_lcm)
target_compile_options(lcm_local_check PRIVATE -Wall -Wextra)
add_test(NAME security.lcm_local_loopback
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_local_loopback.sh ${CMAKE_BINARY_DIR} 7980)
set_tests_properties(security.lcm_local_loopback PROPERTIES LABELS "security" TIMEOUT 60
                     SKIP_RETURN_CODE 77)

# The scenario loader (tools/scenario/scenario.py, Python): a mutation fuzzer run for a
# bounded time on the committed scenarios and corpus/scenario (no clang needed).
add_test(NAME security.fuzz_scenario
  COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_scenario.py 20 ${CMAKE_CURRENT_BINARY_DIR}/fuzz_scenario_crashes
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario ${COSMOS_SOURCE_DIR}/scenarios
          ${COSMOS_SOURCE_DIR}/scenarios/variants)
set_tests_properties(security.fuzz_scenario PROPERTIES LABELS "security;fuzz" TIMEOUT 120)

# libFuzzer targets, built with clang-14 (the project compiler is gcc) from the lcm-gen C
# decoders and the daemons' own validation sources; seed corpus committed in corpus/
# (make_seeds.py), new inputs go to the build tree.
find_program(CLANG14 clang-14)
find_program(CLANGXX14 clang++-14)
set(_gen ${CMAKE_BINARY_DIR}/lcm_types/c)
set(_fz_flags -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
set(_rtcd ${COSMOS_SOURCE_DIR}/rt_control/daemon)
macro(lcm_fuzz name corpus)
  set(_bin ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME security.${name}
    COMMAND ${_bin} -max_total_time=20 -rss_limit_mb=1024 -print_final_stats=1
            ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(security.${name} PROPERTIES LABELS "security;fuzz" TIMEOUT 120)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
endmacro()
if(CLANG14 AND CLANGXX14)
  foreach(m STATE:1:state:robot_state_t REQUEST:2:request:control_request_t GT:3:gt:sim_ground_truth_t)
    string(REPLACE ":" ";" _m ${m})
    list(GET _m 0 _what)
    list(GET _m 1 _id)
    list(GET _m 2 _corpus)
    list(GET _m 3 _type)
    string(TOLOWER ${_what} _lw)
    set(_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_rtcd_${_lw})
    set(_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_rtcd_rx.c ${_rtcd}/rtcd_check.c
        ${_gen}/cosmos_robot_state_t.c ${_gen}/cosmos_control_request_t.c
        ${_gen}/cosmos_sim_ground_truth_t.c)
    add_custom_command(OUTPUT ${_bin}
      COMMAND ${CLANG14} -std=c11 ${_fz_flags} -DFUZZ_MSG=${_id} -I${_rtcd} -I${_gen} ${_src}
              -llcm -lm -o ${_bin}
      DEPENDS ${_src} ${_rtcd}/rtcd_check.h cosmos_lcm_c
      COMMENT "Building the ${_what} receive fuzzer with clang-14")
    add_custom_target(fuzz_rtcd_${_lw}_bin ALL DEPENDS ${_bin})
    lcm_fuzz(fuzz_rtcd_${_lw} ${_corpus})
  endforeach()
  set(_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_cmd_check)
  set(_sb ${COSMOS_SOURCE_DIR}/sim_bridge/src)
  add_custom_command(OUTPUT ${_bin}
    COMMAND ${CLANG14} -std=c11 ${_fz_flags} -c -I${_gen} ${_gen}/cosmos_joint_cmd_t.c
            -o ${_bin}_joint_cmd_t.o
    COMMAND ${CLANGXX14} -std=c++17 ${_fz_flags} -I${_sb} -I${_gen}
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cmd_check.cpp ${_sb}/cmd_check.cpp
            ${_bin}_joint_cmd_t.o -llcm -lm -o ${_bin}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cmd_check.cpp ${_sb}/cmd_check.cpp
            ${_sb}/cmd_check.hpp cosmos_lcm_c
    COMMENT "Building the CMD validation fuzzer with clang++-14")
  add_custom_target(fuzz_cmd_check_bin ALL DEPENDS ${_bin})
  lcm_fuzz(fuzz_cmd_check cmd)
  # offline_opt's config loader (JSON text in, a Config or one line out); relative paths
  # in the input resolve against offline_opt/configs, as the committed configs expect.
  set(_bin ${CMAKE_CURRENT_BINARY_DIR}/fuzz_opt_config)
  set(_app ${COSMOS_SOURCE_DIR}/offline_opt/app)
  add_custom_command(OUTPUT ${_bin}
    COMMAND ${CLANGXX14} -std=c++17 ${_fz_flags} -I${_app} -I${COSMOS_SOURCE_DIR}/offline_opt/formulation
            -DFUZZ_CONFIG_DIR=${COSMOS_SOURCE_DIR}/offline_opt/configs
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_opt_config.cpp ${_app}/config.cpp -o ${_bin}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_opt_config.cpp ${_app}/config.cpp ${_app}/config.hpp
            ${COSMOS_SOURCE_DIR}/offline_opt/formulation/gait_spec.hpp
    COMMENT "Building the offline_opt config fuzzer with clang++-14")
  add_custom_target(fuzz_opt_config_bin ALL DEPENDS ${_bin})
  lcm_fuzz(fuzz_opt_config opt_config)
else()
  cosmos_unavailable_test(security.fuzz 1 "security fuzz: clang-14 not found: install clang-14 libfuzzer-14-dev (scripts/setup.sh)")
  set_tests_properties(security.fuzz PROPERTIES LABELS "security;fuzz")
endif()
