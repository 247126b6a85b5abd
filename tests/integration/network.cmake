# Monte Carlo tests of radar networks (paper §5–§6) on the shipped scenarios
# (fixed seeds; each test well under a minute on one core).
if(TARGET ssrbias_sim_yaml)
  add_executable(network_montecarlo_tests ${PROJECT_SOURCE_DIR}/tests/montecarlo/network_montecarlo_test.cpp)
  target_link_libraries(network_montecarlo_tests PRIVATE ssrbias_sim_yaml ssrbias_core GTest::gtest_main)
  target_compile_options(network_montecarlo_tests PRIVATE ${SSRBIAS_WARNINGS})
  target_compile_definitions(network_montecarlo_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(network_montecarlo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS montecarlo)
endif()

# Robustness on faulty plot streams (issue 10): a reduced run count here;
# tools/robust_mc.sh runs the full count (SSRBIAS_ROBUST_RUNS) for the README.
if(TARGET ssrbias_sim_yaml)
  add_executable(robust_montecarlo_tests ${PROJECT_SOURCE_DIR}/tests/montecarlo/robust_montecarlo_test.cpp)
  target_link_libraries(robust_montecarlo_tests PRIVATE ssrbias_sim_yaml ssrbias_core GTest::gtest_main)
  target_compile_options(robust_montecarlo_tests PRIVATE ${SSRBIAS_WARNINGS})
  target_compile_definitions(robust_montecarlo_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(robust_montecarlo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS montecarlo)
endif()
