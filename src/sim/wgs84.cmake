# WGS-84 mode of the simulator (geo layer + the flat simulator). Meant to be
# included at the end of src/sim/CMakeLists.txt (`include(wgs84.cmake)`);
# until then tests/integration/geo.cmake includes it. Paths are absolute so it
# works from either place.
if(TARGET ssrbias_geo AND TARGET ssrbias_sim AND NOT TARGET ssrbias_sim_wgs84)
  # Pure generation: core + geo + sim (no files, no YAML).
  add_library(ssrbias_sim_wgs84 ${PROJECT_SOURCE_DIR}/src/sim/wgs84_simulate.cpp)
  target_link_libraries(ssrbias_sim_wgs84 PUBLIC ssrbias_sim ssrbias_geo)
  target_compile_options(ssrbias_sim_wgs84 PRIVATE ${SSRBIAS_WARNINGS})
  set_target_properties(ssrbias_sim_wgs84 PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(TARGET ssrbias_sim_yaml)
    # Scenario files and the ssrbias-sim run (yaml-cpp, io writers).
    add_library(ssrbias_sim_wgs84_yaml ${PROJECT_SOURCE_DIR}/src/sim/wgs84_scenario_yaml.cpp)
    target_link_libraries(ssrbias_sim_wgs84_yaml PUBLIC ssrbias_sim_wgs84 ssrbias_sim_yaml ssrbias_io PRIVATE yaml-cpp)
    target_compile_options(ssrbias_sim_wgs84_yaml PRIVATE ${SSRBIAS_WARNINGS})
    set_target_properties(ssrbias_sim_wgs84_yaml PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
endif()
