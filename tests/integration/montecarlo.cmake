# Monte Carlo tests of the estimator on the shipped scenarios (fixed seeds;
# ssrbias_montecarlo_tests() is in tests/CMakeLists.txt).
if(TARGET ssrbias_sim_yaml)
  set(mc ${PROJECT_SOURCE_DIR}/tests/montecarlo)
  # The paper's 2-radar case (§5) and the ADS-B reference solve.
  ssrbias_montecarlo_tests(montecarlo_tests SOURCES ${mc}/paper_montecarlo_test.cpp ${mc}/adsb_reference_test.cpp)
  # Terminal-area traffic: own kinematics vs the tracker's velocities.
  ssrbias_montecarlo_tests(terminal_montecarlo_tests SOURCES ${mc}/terminal_montecarlo_test.cpp)
  # ADS-B inside the joint filter, against its Cramér–Rao bound.
  ssrbias_montecarlo_tests(adsb_filter_tests SOURCES ${mc}/adsb_filter_test.cpp)
  # Time-stamp bias: the 4-term model at its bound, the 3-term model's bias.
  ssrbias_montecarlo_tests(time_bias_montecarlo_tests SOURCES ${mc}/time_bias_montecarlo_test.cpp)
  # A radar only ADS-B sees: all four terms, time bias included, at the bound.
  ssrbias_montecarlo_tests(time_bias_isolated_tests SOURCES ${mc}/time_bias_isolated_test.cpp)
endif()
