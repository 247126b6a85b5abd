# ssrbias-sim (docs/design.md "Command lines"): scenario → config.yaml, plots.csv,
# tracks.csv, truth.json.
if(TARGET ssrbias_sim_yaml)
  add_executable(ssrbias-sim ${CMAKE_CURRENT_LIST_DIR}/sim.cpp)
  target_link_libraries(ssrbias-sim PRIVATE ssrbias_apps_common ssrbias_sim_yaml)
  target_compile_options(ssrbias-sim PRIVATE ${SSRBIAS_WARNINGS})
  if(TARGET ssrbias_sim_wgs84_yaml)
    target_link_libraries(ssrbias-sim PRIVATE ssrbias_sim_wgs84_yaml)
    target_compile_definitions(ssrbias-sim PRIVATE SSRBIAS_HAVE_GEO)
  endif()
  install(TARGETS ssrbias-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# ssrbias-trajectories: a recording's CAT062 tracks → a scenario's aircraft
# (needs the geo layer for the system plane).
if(TARGET ssrbias_sim_yaml AND TARGET ssrbias_geo)
  add_executable(ssrbias-trajectories ${CMAKE_CURRENT_LIST_DIR}/trajectories.cpp)
  target_link_libraries(ssrbias-trajectories PRIVATE ssrbias_apps_common ssrbias_sim_yaml ssrbias_geo)
  target_compile_options(ssrbias-trajectories PRIVATE ${SSRBIAS_WARNINGS})
  install(TARGETS ssrbias-trajectories RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
