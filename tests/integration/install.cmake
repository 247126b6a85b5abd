# Install test: cmake --install into a temporary prefix twice with
# an edited configuration in between; the installed daemon starts from the
# installed configuration (DDS on the installed loopback profile); --prefix
# /usr with DESTDIR; systemd-analyze verify / security on the installed unit;
# the .deb that CPack makes.
if(SSRBIAS_PYTHON)
  set(_with_daemon "")
  if(TARGET ssrbiasd)
    set(_with_daemon --daemon)
  endif()
  add_test(NAME install.prefix_edit_survives_daemon_starts
    COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/integration/install_test.py
      --cmake ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR}
      --work ${CMAKE_CURRENT_BINARY_DIR}/install_test ${_with_daemon}
      --cpack ${CMAKE_CPACK_COMMAND})
  set_tests_properties(install.prefix_edit_survives_daemon_starts PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 180 LABELS "install;integration")
endif()
