# ssrbiasd: the deployed service on Fast DDS (DESIGN "Command lines", issue 5).
if(TARGET ssrbias_dds)
  add_executable(ssrbiasd ${CMAKE_CURRENT_SOURCE_DIR}/daemon.cpp)
  target_link_libraries(ssrbiasd PRIVATE ssrbias_apps_common ssrbias_dds ssrbias_io spdlog::spdlog Threads::Threads)
  target_compile_options(ssrbiasd PRIVATE ${SSRBIAS_WARNINGS})
  # system.projection wgs84 needs the geo layer's projection (as ssrbias-replay).
  if(TARGET ssrbias_geo)
    target_link_libraries(ssrbiasd PRIVATE ssrbias_geo)
    target_compile_definitions(ssrbiasd PRIVATE SSRBIAS_HAVE_GEO)
  endif()
  install(TARGETS ssrbiasd RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

  # systemd unit (deploy/ssrbiasd.service is a template) with the install
  # paths of this build; the configs are installed by the top-level
  # install(DIRECTORY config/ ...) into <prefix>/<sysconfdir>/ssrbias.
  set(SSRBIAS_INSTALL_BINDIR "${CMAKE_INSTALL_FULL_BINDIR}")
  if(IS_ABSOLUTE "${CMAKE_INSTALL_SYSCONFDIR}")
    set(SSRBIAS_INSTALL_CONFDIR "${CMAKE_INSTALL_SYSCONFDIR}/ssrbias")
  else()
    set(SSRBIAS_INSTALL_CONFDIR "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}/ssrbias")
  endif()
  configure_file(${PROJECT_SOURCE_DIR}/deploy/ssrbiasd.service
                 ${CMAKE_CURRENT_BINARY_DIR}/ssrbiasd.service @ONLY)
  # <prefix>/lib/systemd/system is on systemd's unit path for /usr and /usr/local.
  # The unit names the configure-time prefix: install with the same prefix.
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ssrbiasd.service DESTINATION lib/systemd/system)
endif()
