# Install-time part of deploy/install.cmake (run by `cmake --install`, in
# script mode, after the SSRBIAS_* variables it sets). CMAKE_INSTALL_PREFIX is
# the install-time prefix here; file(INSTALL) adds DESTDIR itself, the
# existence checks add it by hand, and no path written into a file has it.

# GNUInstallDirs' FULL rule for the sysconfdir, applied to the install-time
# prefix: /usr → /etc, /opt/<pkg> → /etc/opt/<pkg>, otherwise <prefix>/etc.
function(ssrbias_full_dir out dir special)
  if(IS_ABSOLUTE "${dir}")
    set(full "${dir}")
  elseif(special AND CMAKE_INSTALL_PREFIX MATCHES "^/$")
    set(full "/${dir}")
  elseif(special AND CMAKE_INSTALL_PREFIX MATCHES "^/usr/?$")
    set(full "/${dir}")
  elseif(special AND CMAKE_INSTALL_PREFIX MATCHES "^/opt/([^/]+)/?$")
    set(full "/${dir}/opt/${CMAKE_MATCH_1}")
  else()
    string(REGEX REPLACE "/$" "" prefix "${CMAKE_INSTALL_PREFIX}")
    set(full "${prefix}/${dir}")
  endif()
  set(${out} "${full}" PARENT_SCOPE)
endfunction()

ssrbias_full_dir(confdir "${SSRBIAS_SYSCONFDIR}" ON)
set(confdir "${confdir}/ssrbias")
ssrbias_full_dir(bindir "${SSRBIAS_BINDIR}" OFF)
ssrbias_full_dir(docdir "${SSRBIAS_DOCDIR}" OFF)
ssrbias_full_dir(unitdir "${SSRBIAS_UNITDIR}" OFF)
file(MAKE_DIRECTORY "${SSRBIAS_STAGING_DIR}")

# The installed ssrbiasd.yaml is the example with the checkpoint on, in the
# unit's StateDirectory (/var/lib/ssrbias whatever the prefix: systemd's).
file(READ "${SSRBIAS_SOURCE_DIR}/config/ssrbiasd.yaml" yaml)
set(off "  #   checkpoint: /var/lib/ssrbias/checkpoint")
set(on "    checkpoint: /var/lib/ssrbias/checkpoint")
string(FIND "${yaml}" "${off}" at)
if(at LESS 0)
  message(FATAL_ERROR "config/ssrbiasd.yaml: the line \"${off}\" the install enables is missing")
endif()
string(REPLACE "${off}" "${on}" yaml "${yaml}")
file(WRITE "${SSRBIAS_STAGING_DIR}/ssrbiasd.yaml" "${yaml}")

# A configuration file is installed only where there is none or it is the
# same; an edited one is kept and the new one goes beside it as .example.
function(ssrbias_install_conf source name)
  set(target "$ENV{DESTDIR}${confdir}/${name}")
  if(EXISTS "${target}")
    file(SHA256 "${target}" have)
    file(SHA256 "${source}" new)
    if(NOT have STREQUAL new)
      message(STATUS "Keeping edited: ${target} (the new default is ${name}.example)")
      file(INSTALL DESTINATION "${confdir}" TYPE FILE FILES "${source}" RENAME "${name}.example")
      return()
    endif()
  endif()
  file(INSTALL DESTINATION "${confdir}" TYPE FILE FILES "${source}" RENAME "${name}")
endfunction()
ssrbias_install_conf("${SSRBIAS_STAGING_DIR}/ssrbiasd.yaml" ssrbiasd.yaml)
ssrbias_install_conf("${SSRBIAS_SOURCE_DIR}/config/dds_profiles.xml" dds_profiles.xml)
ssrbias_install_conf("${SSRBIAS_SOURCE_DIR}/config/dds_profiles_loopback.xml" dds_profiles_loopback.xml)

# The unit names this prefix's programs and configuration.
if(SSRBIAS_WITH_DAEMON)
  set(SSRBIAS_INSTALL_BINDIR "${bindir}")
  set(SSRBIAS_INSTALL_CONFDIR "${confdir}")
  set(SSRBIAS_INSTALL_DOCDIR "${docdir}")
  configure_file("${SSRBIAS_SOURCE_DIR}/deploy/ssrbiasd.service" "${SSRBIAS_STAGING_DIR}/ssrbiasd.service" @ONLY)
  file(INSTALL DESTINATION "${unitdir}" TYPE FILE FILES "${SSRBIAS_STAGING_DIR}/ssrbiasd.service")
endif()
