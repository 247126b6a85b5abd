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
