# Monte Carlo tests of the estimator on the shipped scenarios (fixed seeds).
if(TARGET ssrbias_sim_yaml)
  add_executable(montecarlo_tests ${PROJECT_SOURCE_DIR}/tests/montecarlo/paper_montecarlo_test.cpp
                                  ${PROJECT_SOURCE_DIR}/tests/montecarlo/adsb_reference_test.cpp)
  target_link_libraries(montecarlo_tests PRIVATE ssrbias_sim_yaml ssrbias_core GTest::gtest_main)
  target_compile_definitions(montecarlo_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(montecarlo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS montecarlo)
endif()

# Terminal-area traffic (issue 15): own kinematics vs the tracker's velocities.
if(TARGET ssrbias_sim_yaml)
  add_executable(terminal_montecarlo_tests ${PROJECT_SOURCE_DIR}/tests/montecarlo/terminal_montecarlo_test.cpp)
  target_link_libraries(terminal_montecarlo_tests PRIVATE ssrbias_sim_yaml ssrbias_core GTest::gtest_main)
  target_compile_definitions(terminal_montecarlo_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(terminal_montecarlo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS montecarlo)
endif()

# ADS-B inside the joint filter (issue 13), against its Cramér–Rao bound.
if(TARGET ssrbias_sim_yaml)
  add_executable(adsb_filter_tests ${PROJECT_SOURCE_DIR}/tests/montecarlo/adsb_filter_test.cpp)
  target_link_libraries(adsb_filter_tests PRIVATE ssrbias_sim_yaml ssrbias_core GTest::gtest_main)
  target_compile_definitions(adsb_filter_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(adsb_filter_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS montecarlo)
endif()

# Time-stamp bias (issue 13): the 4-term model at its bound, the 3-term model's bias.
if(TARGET ssrbias_sim_yaml)
  add_executable(time_bias_montecarlo_tests ${PROJECT_SOURCE_DIR}/tests/montecarlo/time_bias_montecarlo_test.cpp)
  target_link_libraries(time_bias_montecarlo_tests PRIVATE ssrbias_sim_yaml ssrbias_core GTest::gtest_main)
  target_compile_definitions(time_bias_montecarlo_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(time_bias_montecarlo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS montecarlo)
endif()
