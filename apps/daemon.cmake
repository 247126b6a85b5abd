# ssrbiasd: the deployed service on Fast DDS (docs/design.md "Command lines").
if(TARGET ssrbias_dds)
  add_executable(ssrbiasd ${CMAKE_CURRENT_SOURCE_DIR}/daemon.cpp)
  target_link_libraries(ssrbiasd PRIVATE ssrbias_apps_common ssrbias_dds ssrbias_ops ssrbias_io spdlog::spdlog Threads::Threads)
  target_compile_options(ssrbiasd PRIVATE ${SSRBIAS_WARNINGS})
  # system.projection wgs84 needs the geo layer's projection (as ssrbias-replay).
  if(TARGET ssrbias_geo)
    target_link_libraries(ssrbiasd PRIVATE ssrbias_geo)
    target_compile_definitions(ssrbiasd PRIVATE SSRBIAS_HAVE_GEO)
  endif()
  install(TARGETS ssrbiasd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # The systemd unit is installed by deploy/install.cmake.
endif()
