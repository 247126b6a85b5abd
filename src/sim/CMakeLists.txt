# ssrbias_sim: pure scenario generation (core + Eigen + std, no files, no YAML),
# fast enough for the Monte Carlo tests to call Simulate() hundreds of times.
add_library(ssrbias_sim
  scenario.cpp
  traffic.cpp
  plot_generation.cpp
  trajectory.cpp
  recorded_track.cpp
  simulate.cpp
  adsb_sim.cpp
)
target_include_directories(ssrbias_sim PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ssrbias_sim PUBLIC ssrbias_core)
target_compile_options(ssrbias_sim PRIVATE ${SSRBIAS_WARNINGS})
set_target_properties(ssrbias_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ssrbias_sim_yaml: scenario files (yaml-cpp) and the run's output files. The
# scenario's `service` section is read, and config.yaml written, by the
# service's own config code (ssrbias_io), so the two never disagree on keys.
add_library(ssrbias_sim_yaml
  scenario_yaml.cpp
  writers.cpp
  recorded_track_io.cpp
)
target_link_libraries(ssrbias_sim_yaml PUBLIC ssrbias_sim ssrbias_io PRIVATE yaml-cpp)
target_compile_options(ssrbias_sim_yaml PRIVATE ${SSRBIAS_WARNINGS})
set_target_properties(ssrbias_sim_yaml PROPERTIES POSITION_INDEPENDENT_CODE ON)

# WGS-84 mode (needs the geo layer).
include(${CMAKE_CURRENT_SOURCE_DIR}/wgs84.cmake)
