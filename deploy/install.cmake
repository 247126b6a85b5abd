# Install rules of ssrbias, GNUInstallDirs throughout. Included
# from the top-level CMakeLists.txt after the applications.
#
#   <prefix>/bin/                      ssrbiasd, ssrbias-replay, ssrbias-sim, ssrbias-trajectories, ssrbias-asterix-bridge
#   <sysconfdir>/ssrbias/              ssrbiasd.yaml, dds_profiles.xml, dds_profiles_loopback.xml
#                                      (/etc/ssrbias for the /usr prefix; an edited file is kept and
#                                      the new one installed beside it as <file>.example)
#   <datadir>/ssrbias/config/          pristine copies of those three files
#   <datadir>/ssrbias/scenarios/       simulator scenarios
#   <datadir>/ssrbias/idl/             ssrbias_msgs.idl (the DDS types)
#   <docdir>/                          README.md and the docs/ tree (design, method, operations,
#                                      reference/, results/, figures/)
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
# The whole docs/ tree beside the README, so the README's and the pages'
# relative links (design, method, reference, results, figures) resolve in the
# installed copy too.
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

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

# A Debian package: `cpack --config build/CPackConfig.cmake -B build/package`.
# Installed with the /usr prefix (configuration in /etc/ssrbias, marked as
# dpkg conffiles so that an upgrade asks before replacing an edited one).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ssrbias)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "ssrbias maintainers <ssrbias@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "On-line bias estimation and correction for SSR radar networks (ssrbiasd on Fast DDS)")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION net)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "fastdds-tools")  # `fastdds shm clean` after a stop
file(WRITE ${PROJECT_BINARY_DIR}/debian/conffiles
     "/etc/ssrbias/ssrbiasd.yaml\n/etc/ssrbias/dds_profiles.xml\n/etc/ssrbias/dds_profiles_loopback.xml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA ${PROJECT_BINARY_DIR}/debian/conffiles)
include(CPack)
