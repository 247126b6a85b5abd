# Tests of the simulator (src/sim, apps/sim.cpp); sources in tests/sim/.
if(TARGET ssrbias_sim_yaml)
  add_executable(sim_tests
    ${PROJECT_SOURCE_DIR}/tests/sim/simulate_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/sim/scenario_yaml_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/sim/recorded_track_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/sim/scenario_validate_test.cpp
  )
  target_link_libraries(sim_tests PRIVATE ssrbias_sim_yaml ssrbias_io GTest::gtest_main)
  target_compile_definitions(sim_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(sim_tests PRIVATE ${SSRBIAS_WARNINGS})
  gtest_discover_tests(sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 60)
endif()

if(TARGET ssrbias-sim AND SSRBIAS_PYTHON)
  # ssrbias-sim on the shipped paper scenario: files, truth, exit codes,
  # reproducibility, --plots-only; then (when built) ssrbias-replay on the
  # output and the figures tool on the replay's estimates.
  set(_sim_check ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/sim/check_sim_output.py
      --sim $<TARGET_FILE:ssrbias-sim>
      --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
      --big-scenario ${PROJECT_SOURCE_DIR}/config/scenarios/throughput_4radar.yaml
      --work ${CMAKE_CURRENT_BINARY_DIR}/sim_paper)
  if(TARGET ssrbias-replay)
    list(APPEND _sim_check --replay $<TARGET_FILE:ssrbias-replay>
         --plot-tool ${PROJECT_SOURCE_DIR}/tools/plot_estimates.py)
  endif()
  add_test(NAME sim.paper_scenario_files COMMAND ${_sim_check})
  set_tests_properties(sim.paper_scenario_files PROPERTIES TIMEOUT 300)
endif()

if(TARGET ssrbias-sim AND TARGET ssrbias-trajectories AND SSRBIAS_PYTHON)
  # A simulated recording's CAT062 tracks flown again by ssrbias-trajectories.
  add_test(NAME cli.trajectories
           COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/sim/trajectories_cli_test.py
                   --sim $<TARGET_FILE:ssrbias-sim> --trajectories $<TARGET_FILE:ssrbias-trajectories>
                   --work ${CMAKE_CURRENT_BINARY_DIR}/trajectories_cli)
  set_tests_properties(cli.trajectories PROPERTIES TIMEOUT 120 LABELS cli)
endif()
