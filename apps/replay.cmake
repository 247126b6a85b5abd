# ssrbias-replay: offline, deterministic replay of a plot file (docs/design.md "Command lines").
add_executable(ssrbias-replay ${CMAKE_CURRENT_SOURCE_DIR}/replay.cpp)
target_link_libraries(ssrbias-replay PRIVATE ssrbias_apps_common ssrbias_io spdlog::spdlog)
target_compile_options(ssrbias-replay PRIVATE ${SSRBIAS_WARNINGS})
# system.projection wgs84 needs the geo layer's projection.
if(TARGET ssrbias_geo)
  target_link_libraries(ssrbias-replay PRIVATE ssrbias_geo)
  target_compile_definitions(ssrbias-replay PRIVATE SSRBIAS_HAVE_GEO)
endif()
# --dds: publish the file onto DDS (apps/replay_dds.cpp, built with the dds layer).
if(TARGET ssrbias_dds AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/replay_dds.cpp)
  target_sources(ssrbias-replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/replay_dds.cpp)
  target_link_libraries(ssrbias-replay PRIVATE ssrbias_dds)
  target_compile_definitions(ssrbias-replay PRIVATE SSRBIAS_HAVE_DDS)
endif()
install(TARGETS ssrbias-replay RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
