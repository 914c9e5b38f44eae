include(GoogleTest)

# The in-process closed loop of a controller against a plant, without the
# testbed (tests/harness): what the flat-parameterization comparison and the
# solver benchmark need, and nothing a scenario run does.
add_library(harness STATIC harness/cases.cc harness/metrics.cc)
target_link_libraries(harness PUBLIC common)

function(drhc_test name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE common GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 ${ARGN})
endfunction()

drhc_test(models_test)
drhc_test(spline_test)
drhc_test(cost_test)
drhc_test(flat_test)
drhc_test(centralized_test)
drhc_test(separation_test)
drhc_test(solver_test)
drhc_test(dense_lm_test)
target_link_libraries(dense_lm_test PRIVATE harness)
drhc_test(closed_loop_test)
target_link_libraries(closed_loop_test PRIVATE harness)
drhc_test(frozen_problems_test)
target_link_libraries(frozen_problems_test PRIVATE harness ceres_lm)
drhc_test(wire_test)
drhc_test(quantile_sketch_test)
drhc_test(clock_test)
# Timing-sensitive process tests run alone (no other test competing for the 2 cores).
drhc_test(testbed_test)
drhc_test(node_logic_test)
drhc_test(config_test)
drhc_test(cores_test)
target_compile_definitions(cores_test PRIVATE
  DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios")
drhc_test(view_test)
target_compile_definitions(view_test PRIVATE
  DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios")
drhc_test(sysid_test)
target_compile_definitions(sysid_test PRIVATE
  DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios")
target_compile_definitions(config_test PRIVATE
  DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios")
drhc_test(net_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)
target_compile_definitions(net_test PRIVATE
  DRHC_CLOCK_MASTER="$<TARGET_FILE:clock_master>"
  DRHC_CLOCK_CLIENT="$<TARGET_FILE:clock_client>"
  DRHC_COMM_PROBE="$<TARGET_FILE:comm_probe>")
add_dependencies(net_test clock_master clock_client comm_probe)
drhc_test(testbed_process_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)
target_compile_definitions(testbed_process_test PRIVATE
  DRHC_CLOCK_MASTER="$<TARGET_FILE:clock_master>"
  DRHC_PLANT_SIM="$<TARGET_FILE:plant_sim>"
  DRHC_VISION_EMULATOR="$<TARGET_FILE:vision_emulator>"
  DRHC_RADIO_BRIDGE="$<TARGET_FILE:radio_bridge>")
add_dependencies(testbed_process_test clock_master plant_sim vision_emulator radio_bridge)
drhc_test(node_process_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 120)
target_compile_definitions(node_process_test PRIVATE
  DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios"
  DRHC_CLOCK_MASTER="$<TARGET_FILE:clock_master>"
  DRHC_PLANT_SIM="$<TARGET_FILE:plant_sim>"
  DRHC_VISION_EMULATOR="$<TARGET_FILE:vision_emulator>"
  DRHC_RADIO_BRIDGE="$<TARGET_FILE:radio_bridge>"
  DRHC_NODE="$<TARGET_FILE:node>")
add_dependencies(node_process_test clock_master plant_sim vision_emulator radio_bridge node)
# Whole fleets through the launcher (it runs build/bin's executables).
drhc_test(fleet_process_test PROPERTIES RUN_SERIAL TRUE TIMEOUT 240)
target_compile_definitions(fleet_process_test PRIVATE
  DRHC_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scripts/scenarios"
  DRHC_EXPERIMENT="${CMAKE_SOURCE_DIR}/scripts/experiment")
add_dependencies(fleet_process_test clock_master plant_sim vision_emulator radio_bridge node)

add_subdirectory(bench)
add_subdirectory(fuzz)
target_compile_definitions(wire_test PRIVATE
  DRHC_CORPUS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")

# Experiments through the launcher: every committed scenario in lockstep
# against the thesis's bounds, lockstep determinism, and one real-process
# run's metrics, plots and report (tests/experiments_test.py).
file(GLOB drhc_scenarios CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/scripts/scenarios/*.yaml")
set(drhc_experiments_test "${CMAKE_CURRENT_SOURCE_DIR}/experiments_test.py")
foreach(file ${drhc_scenarios})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME experiments.lockstep.${name}
           COMMAND /usr/bin/python3 ${drhc_experiments_test} scenario ${name})
  set_tests_properties(experiments.lockstep.${name} PROPERTIES TIMEOUT 300
                       ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
endforeach()
add_test(NAME experiments.lockstep_determinism
         COMMAND /usr/bin/python3 ${drhc_experiments_test} determinism)
set_tests_properties(experiments.lockstep_determinism PROPERTIES TIMEOUT 300
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.scale_scenario
         COMMAND /usr/bin/python3 ${drhc_experiments_test} scale)
set_tests_properties(experiments.scale_scenario PROPERTIES TIMEOUT 120
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.lattice
         COMMAND /usr/bin/python3 ${drhc_experiments_test} lattice)
set_tests_properties(experiments.lattice PROPERTIES TIMEOUT 300
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.obstacle_ring
         COMMAND /usr/bin/python3 ${drhc_experiments_test} obstacle_ring)
set_tests_properties(experiments.obstacle_ring PROPERTIES TIMEOUT 300
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.lockstep_modes
         COMMAND /usr/bin/python3 ${drhc_experiments_test} modes)
set_tests_properties(experiments.lockstep_modes PROPERTIES TIMEOUT 300
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.dense_backend
         COMMAND /usr/bin/python3 ${drhc_experiments_test} backends)
set_tests_properties(experiments.dense_backend PROPERTIES TIMEOUT 600
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.processes_report
         COMMAND /usr/bin/python3 ${drhc_experiments_test} processes)
set_tests_properties(experiments.processes_report PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.fault_schedule
         COMMAND /usr/bin/python3 ${drhc_experiments_test} faults)
set_tests_properties(experiments.fault_schedule PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
# The viewer in headless Chromium: a lockstep replay and a live process run
# (tests/viewer_test.py).
foreach(what replay live)
  add_test(NAME viewer.${what} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_test.py ${what})
  set_tests_properties(viewer.${what} PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
                       ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
endforeach()
add_test(NAME experiments.leader_clock
         COMMAND /usr/bin/python3 ${drhc_experiments_test} leader_clock)
set_tests_properties(experiments.leader_clock PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
# A fleet across three network-namespace hosts (root; skipped otherwise).
add_test(NAME experiments.hosts COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/hosts_test.py)
set_tests_properties(experiments.hosts PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE SKIP_RETURN_CODE 77
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
# Hostile datagrams against a running fleet (experiments_test.py flood).
add_executable(wire_flood wire_flood.cc)
target_link_libraries(wire_flood PRIVATE common)
add_test(NAME experiments.flood
         COMMAND /usr/bin/python3 ${drhc_experiments_test} flood)
set_tests_properties(experiments.flood PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.link_faults
         COMMAND /usr/bin/python3 ${drhc_experiments_test} link_faults)
set_tests_properties(experiments.link_faults PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.no_orphans
         COMMAND /usr/bin/python3 ${drhc_experiments_test} orphans)
set_tests_properties(experiments.no_orphans PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.centralized
         COMMAND /usr/bin/python3 ${drhc_experiments_test} centralized)
set_tests_properties(experiments.centralized PROPERTIES TIMEOUT 240 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")
add_test(NAME experiments.neighbourhood
         COMMAND /usr/bin/python3 ${drhc_experiments_test} neighbourhood)
set_tests_properties(experiments.neighbourhood PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")

add_test(NAME experiments.signed_processes
         COMMAND /usr/bin/python3 ${drhc_experiments_test} signed)
set_tests_properties(experiments.signed_processes PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE
                     ENVIRONMENT "DRHC_BIN=${CMAKE_BINARY_DIR}/bin")

# The layers of common/ (docs/architecture.md): no include cycle between folders,
# executables include only common/, and the documented graph is current.
add_test(NAME include_graph COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/include_graph --check)
