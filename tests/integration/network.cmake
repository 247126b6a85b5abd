# Monte Carlo tests of radar networks (paper §5–§6) on the shipped scenarios
# (fixed seeds; each test well under a minute on one core).
if(TARGET ssrbias_sim_yaml)
  ssrbias_montecarlo_tests(network_montecarlo_tests
                           SOURCES ${PROJECT_SOURCE_DIR}/tests/montecarlo/network_montecarlo_test.cpp)
  # Robustness on faulty plot streams: a reduced run count here;
  # tools/robust_mc.sh runs the full count (SSRBIAS_ROBUST_RUNS) for the README.
  ssrbias_montecarlo_tests(robust_montecarlo_tests TIMEOUT 900
                           SOURCES ${PROJECT_SOURCE_DIR}/tests/montecarlo/robust_montecarlo_test.cpp)
endif()
