# Install rules of ssrbias (issue 14), GNUInstallDirs throughout. Included
# from the top-level CMakeLists.txt after the applications.
#
#   <prefix>/bin/                      ssrbiasd, ssrbias-replay, ssrbias-sim
#   <sysconfdir>/ssrbias/              ssrbiasd.yaml, dds_profiles.xml, dds_profiles_loopback.xml
#                                      (/etc/ssrbias for the /usr prefix; an edited file is kept and
#                                      the new one installed beside it as <file>.example)
#   <datadir>/ssrbias/config/          pristine copies of those three files
#   <datadir>/ssrbias/scenarios/       simulator scenarios
#   <datadir>/ssrbias/idl/             ssrbias_msgs.idl (the DDS types)
#   <docdir>/                          README.md, operations.md, reference/
#   <prefix>/lib/systemd/system/       ssrbiasd.service, with the paths of the prefix given at
#                                      *install* time (cmake --install build --prefix P)
#
# Paths that depend on the prefix are computed when installing, not when
# configuring, so `--prefix` and DESTDIR give a consistent tree
# (deploy/install_site.cmake).
set(SSRBIAS_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING
    "systemd unit directory, relative to the install prefix (or absolute)")

install(DIRECTORY config/scenarios/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ssrbias/scenarios)
install(FILES config/ssrbiasd.yaml config/dds_profiles.xml config/dds_profiles_loopback.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ssrbias/config)
install(FILES idl/ssrbias_msgs.idl DESTINATION ${CMAKE_INSTALL_DATADIR}/ssrbias/idl)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
if(EXISTS ${PROJECT_SOURCE_DIR}/docs/operations.md)
  install(FILES docs/operations.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/docs/reference)
  install(DIRECTORY docs/reference/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/reference)
endif()

# Site files and the unit: at install time, from the install-time prefix.
set(_daemon OFF)
if(TARGET ssrbiasd)
  set(_daemon ON)
endif()
install(CODE "
  set(SSRBIAS_SOURCE_DIR \"${PROJECT_SOURCE_DIR}\")
  set(SSRBIAS_STAGING_DIR \"${PROJECT_BINARY_DIR}/install-staging\")
  set(SSRBIAS_BINDIR \"${CMAKE_INSTALL_BINDIR}\")
  set(SSRBIAS_SYSCONFDIR \"${CMAKE_INSTALL_SYSCONFDIR}\")
  set(SSRBIAS_DOCDIR \"${CMAKE_INSTALL_DOCDIR}\")
  set(SSRBIAS_UNITDIR \"${SSRBIAS_SYSTEMD_UNITDIR}\")
  set(SSRBIAS_WITH_DAEMON ${_daemon})
")
install(SCRIPT deploy/install_site.cmake)
