# One track-linking rule on every input path (core/track_links.hpp; the rule
# itself: tests/unit/track_links_test.cpp): the ASTERIX feed
# (track_link_tests), the DDS mapping (track_link_dds_tests), the CSV replay
# (track_link.csv_replay).
if(TARGET ssrbias_sim_yaml)
  add_executable(track_link_tests ${PROJECT_SOURCE_DIR}/tests/integration/track_link_test.cpp)
  target_link_libraries(track_link_tests PRIVATE ssrbias_sim_yaml ssrbias_io GTest::gtest_main)
  target_compile_definitions(track_link_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(track_link_tests PRIVATE ${SSRBIAS_WARNINGS})
  gtest_discover_tests(track_link_tests DISCOVERY_TIMEOUT 60)
  if(TARGET ssrbias_dds)
    add_executable(track_link_dds_tests ${PROJECT_SOURCE_DIR}/tests/dds/track_link_dds_test.cpp)
    target_link_libraries(track_link_dds_tests PRIVATE ssrbias_dds ssrbias_sim_yaml GTest::gtest_main)
    target_compile_definitions(track_link_dds_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(track_link_dds_tests PRIVATE ${SSRBIAS_WARNINGS})
    gtest_discover_tests(track_link_dds_tests TEST_PREFIX "dds." DISCOVERY_TIMEOUT 60)
  endif()
endif()
if(TARGET ssrbias-replay AND TARGET ssrbias-sim AND SSRBIAS_PYTHON)
  add_test(NAME track_link.csv_replay
    COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/integration/track_link_csv_test.py
      --sim $<TARGET_FILE:ssrbias-sim> --replay $<TARGET_FILE:ssrbias-replay>
      --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/time_bias_4radar.yaml
      --work ${CMAKE_CURRENT_BINARY_DIR}/track_link_csv)
endif()
