# Tests of the geo layer (src/geo) and of the simulator's wgs84 mode; sources
# in tests/geo/.
if(TARGET ssrbias_geo)
  add_executable(geo_tests
    ${PROJECT_SOURCE_DIR}/tests/geo/oblique_stereographic_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/geo/mode_c_height_test.cpp
    ${PROJECT_SOURCE_DIR}/tests/geo/wgs84_projection_test.cpp
  )
  target_link_libraries(geo_tests PRIVATE ssrbias_geo GTest::gtest_main)
  target_compile_options(geo_tests PRIVATE ${SSRBIAS_WARNINGS})
  gtest_discover_tests(geo_tests TEST_PREFIX "geo." DISCOVERY_TIMEOUT 60)

  # The simulator's wgs84 targets (src/sim/wgs84.cmake), until
  # src/sim/CMakeLists.txt includes that file itself.
  if(NOT TARGET ssrbias_sim_wgs84 AND EXISTS ${PROJECT_SOURCE_DIR}/src/sim/wgs84.cmake)
    include(${PROJECT_SOURCE_DIR}/src/sim/wgs84.cmake)
  endif()

  if(TARGET ssrbias_sim_wgs84_yaml)
    add_executable(geo_sim_tests ${PROJECT_SOURCE_DIR}/tests/geo/wgs84_simulate_test.cpp)
    target_link_libraries(geo_sim_tests PRIVATE ssrbias_sim_wgs84_yaml ssrbias_io GTest::gtest_main)
    target_compile_definitions(geo_sim_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(geo_sim_tests PRIVATE ${SSRBIAS_WARNINGS})
    gtest_discover_tests(geo_sim_tests TEST_PREFIX "geo." DISCOVERY_TIMEOUT 60)

    # Monte Carlo on the wgs84 scenarios (fixed seeds; CI budget ~2 min).
    ssrbias_montecarlo_tests(geo_montecarlo_tests SOURCES ${PROJECT_SOURCE_DIR}/tests/geo/wgs84_montecarlo_test.cpp
                             LIBS ssrbias_sim_wgs84_yaml TIMEOUT 300 PREFIX "geo.")

    # The paper's flat simplification against wgs84 on the same data: prints the
    # README table and, with --check, fails unless it shows what the README says.
    add_executable(geo_flat_vs_wgs84 ${PROJECT_SOURCE_DIR}/tests/geo/flat_vs_wgs84.cpp)
    target_link_libraries(geo_flat_vs_wgs84 PRIVATE ssrbias_sim_wgs84_yaml)
    target_compile_definitions(geo_flat_vs_wgs84 PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(geo_flat_vs_wgs84 PRIVATE ${SSRBIAS_WARNINGS})
    add_test(NAME geo.flat_vs_wgs84_table
             COMMAND geo_flat_vs_wgs84 --runs 30 --check
                     --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar_wgs84.yaml)
    set_tests_properties(geo.flat_vs_wgs84_table PROPERTIES TIMEOUT 120)
  endif()
endif()
