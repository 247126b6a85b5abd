# ASTERIX over DDS and UDP, loopback only: the configs the test
# writes load config/dds_profiles_loopback.xml, UDP goes to 127.0.0.1, the
# domain is random in [100, 230] (tests/dds/asterix_bridge_test.py).
if(NOT (TARGET ssrbiasd AND TARGET ssrbias-replay AND TARGET ssrbias-sim AND TARGET ssrbias-dds-probe AND SSRBIAS_PYTHON))
  return()
endif()
set(_asterix_dds_args
  --daemon $<TARGET_FILE:ssrbiasd> --replay $<TARGET_FILE:ssrbias-replay> --sim $<TARGET_FILE:ssrbias-sim>
  --probe $<TARGET_FILE:ssrbias-dds-probe>
  --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
  --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml)
# ssrbias-replay --asterix --dds = the offline --asterix run, to 1e-9.
add_test(NAME dds.asterix_replay_loopback
  COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/dds/asterix_bridge_test.py ${_asterix_dds_args}
          --part replay --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_dds_replay)
set_tests_properties(dds.asterix_replay_loopback PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS "dds;integration")
# The recording as UDP datagrams through ssrbias-asterix-bridge into ssrbiasd:
# malformed datagrams counted, CAT048/CAT063 back over UDP = the offline --asterix-out.
if(TARGET ssrbias-asterix-bridge)
  add_test(NAME dds.asterix_bridge_loopback
    COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/dds/asterix_bridge_test.py ${_asterix_dds_args}
            --bridge $<TARGET_FILE:ssrbias-asterix-bridge>
            --part bridge --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_dds_bridge)
  set_tests_properties(dds.asterix_bridge_loopback PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS "dds;integration")
  # The same with the single-plot topics (--batch 0; the default publishes
  # one PlotBatch per data block and radar).
  add_test(NAME dds.asterix_bridge_single_loopback
    COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/dds/asterix_bridge_test.py ${_asterix_dds_args}
            --bridge $<TARGET_FILE:ssrbias-asterix-bridge> --batch 0
            --part bridge --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_dds_bridge_single)
  set_tests_properties(dds.asterix_bridge_single_loopback PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS "dds;integration")
endif()
# Pass-through: a recording of CAT048, CAT062, CAT021 with CAT034, CAT001 and
# CAT008 blocks mixed in — every block that is not CAT048 comes back once,
# byte for byte, in its place; through the bridge the same as offline
# (tests/dds/asterix_passthrough_test.py; the offline part: replay.cmake).
if(TARGET ssrbias-asterix-bridge)
  add_test(NAME dds.asterix_passthrough_loopback
    COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/dds/asterix_passthrough_test.py
            --daemon $<TARGET_FILE:ssrbiasd> --replay $<TARGET_FILE:ssrbias-replay> --sim $<TARGET_FILE:ssrbias-sim>
            --bridge $<TARGET_FILE:ssrbias-asterix-bridge>
            --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
            --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
            --part bridge --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_passthrough_bridge)
  set_tests_properties(dds.asterix_passthrough_loopback PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS "dds;integration")
endif()
