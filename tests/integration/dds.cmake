# DDS layer tests. Everything stays on the loopback interface: the
# configs the tests write load config/dds_profiles_loopback.xml (builtin
# transports off, SHM + UDPv4 on 127.0.0.1, unicast discovery). The DDS tests
# run serially (RUN_SERIAL) and each run takes a random domain id in
# [100, 230] (--domain 0), so two builds' ctest on one host do not cross-talk.
# /dev/shm is cleaned ("fastdds shm clean") by each test's teardown.
if(NOT TARGET ssrbias_dds)
  return()
endif()

set(SSRBIAS_DDS_TEST_DIR ${PROJECT_SOURCE_DIR}/tests/dds)

# Unit tests: mapping round trips (CDR included), queue, re-sequencer, and the
# service's parts that need no participant (stream sequencer, overload
# shedder, warm start, status fill) and the replay's publisher. No network.
add_executable(ssrbias_dds_tests
  ${SSRBIAS_DDS_TEST_DIR}/mapping_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/queue_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/stream_sequencer_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/overload_shedder_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/warm_start_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/status_publisher_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/counters_test.cpp
  ${SSRBIAS_DDS_TEST_DIR}/replay_publisher_test.cpp)
target_link_libraries(ssrbias_dds_tests PRIVATE ssrbias_dds GTest::gtest_main Threads::Threads nlohmann_json::nlohmann_json)
target_compile_options(ssrbias_dds_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(ssrbias_dds_tests TEST_PREFIX "dds." DISCOVERY_TIMEOUT 30)

# DDS peers of the daemon for the integration test and the benchmark.
add_executable(ssrbias-dds-probe ${SSRBIAS_DDS_TEST_DIR}/dds_probe.cpp)
target_link_libraries(ssrbias-dds-probe PRIVATE ssrbias_dds ssrbias_io spdlog::spdlog)
target_compile_options(ssrbias-dds-probe PRIVATE ${SSRBIAS_WARNINGS})
add_executable(ssrbias-dds-bench ${SSRBIAS_DDS_TEST_DIR}/bench_client.cpp)
target_link_libraries(ssrbias-dds-bench PRIVATE ssrbias_dds ssrbias_io spdlog::spdlog Threads::Threads)
target_compile_options(ssrbias-dds-bench PRIVATE ${SSRBIAS_WARNINGS})

# ssrbiasd + ssrbias-replay --dds over loopback: estimates equal offline to
# 1e-9, every plot corrected exactly once, a late subscriber gets the current
# BiasEstimate at once, bad samples counted, SIGTERM stops cleanly.
if(TARGET ssrbiasd AND TARGET ssrbias-replay AND SSRBIAS_PYTHON)
  set(_sim_arg "")
  if(TARGET ssrbias-sim)
    set(_sim_arg --sim $<TARGET_FILE:ssrbias-sim>)
  endif()
  add_test(NAME dds.loopback_daemon_replay
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/dds_loopback_test.py
      --daemon $<TARGET_FILE:ssrbiasd>
      --replay $<TARGET_FILE:ssrbias-replay>
      --probe $<TARGET_FILE:ssrbias-dds-probe>
      ${_sim_arg}
      --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
      --scenario-wgs84 ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar_wgs84.yaml
      --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
      --domain 0
      --work ${CMAKE_CURRENT_BINARY_DIR}/dds_loopback)
  set_tests_properties(dds.loopback_daemon_replay PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 300 LABELS "dds;integration")

  # ADS-B over DDS: ssr/adsb from ssrbias-replay --dds --adsb and
  # --asterix (CAT021); flat without system.origin: every report refused, counted.
  if(TARGET ssrbias-sim AND TARGET ssrbias_geo)
    add_test(NAME dds.adsb_topic_loopback
      COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/adsb_dds_test.py
        --daemon $<TARGET_FILE:ssrbiasd> --replay $<TARGET_FILE:ssrbias-replay> --sim $<TARGET_FILE:ssrbias-sim>
        --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
        --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
        --work ${CMAKE_CURRENT_BINARY_DIR}/dds_adsb)
    set_tests_properties(dds.adsb_topic_loopback PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS "dds;integration")

    # One recording source (io/recording_source.hpp): offline = DDS replay on a
    # scenario's file, edited with wild time stamps, a NaN time and an unknown
    # radar, twice in a row onto one --mode replay daemon (each stream starts
    # from its starting state); the summaries, estimates and corrected rows equal.
    function(ssrbias_replay_equals_offline name scenario)
      add_test(NAME dds.replay_equals_offline_${name}
        COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/recording_source_dds_test.py
          --daemon $<TARGET_FILE:ssrbiasd> --replay $<TARGET_FILE:ssrbias-replay> --sim $<TARGET_FILE:ssrbias-sim>
          --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/${scenario}.yaml
          --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
          --work ${CMAKE_CURRENT_BINARY_DIR}/dds_recording_source_${name})
      set_tests_properties(dds.replay_equals_offline_${name} PROPERTIES RUN_SERIAL TRUE TIMEOUT 300
        LABELS "dds;integration")
    endfunction()
    # Faults and ADS-B.
    ssrbias_replay_equals_offline(wild_stamps faults_2radar)
    # A time-stamp-bias network with ADS-B and a radar only ADS-B sees: the
    # summary's Δt, its relative and common σ and their observability.
    ssrbias_replay_equals_offline(time_bias time_bias_isolated_3radar)
    # A network whose radar's bias jumps: the jump's count and data time.
    ssrbias_replay_equals_offline(bias_jump bias_step_4radar)
  endif()

  # A bad config or profile is refused at start-up: one line, exit 2.
  add_test(NAME dds.daemon_refuses_bad_profile
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/dds_loopback_test.py
      --daemon $<TARGET_FILE:ssrbiasd> --replay $<TARGET_FILE:ssrbias-replay>
      --probe $<TARGET_FILE:ssrbias-dds-probe>
      --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
      --domain 0 --work ${CMAKE_CURRENT_BINARY_DIR}/dds_startup --startup-errors-only)
  set_tests_properties(dds.daemon_refuses_bad_profile PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 60 LABELS "dds;integration")
endif()

# DDS Security: a test PKI (tools/make-test-pki.sh, openssl);
# credentials refused at start with one line; the secured replay equals the
# offline run; no plot in without credentials, a front-end only on its own
# radar, rogue outputs and forged control not received (and received without
# security: the checks can fail). Loopback only.
find_program(SSRBIAS_OPENSSL openssl)
if(TARGET ssrbiasd AND TARGET ssrbias-replay AND SSRBIAS_PYTHON AND SSRBIAS_OPENSSL)
  add_test(NAME dds.security
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/security_test.py
      --daemon $<TARGET_FILE:ssrbiasd>
      --replay $<TARGET_FILE:ssrbias-replay>
      --probe $<TARGET_FILE:ssrbias-dds-probe>
      --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
      --domain 0
      --work ${CMAKE_CURRENT_BINARY_DIR}/dds_security)
  set_tests_properties(dds.security PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 300 LABELS "dds;integration")
endif()

# The metrics endpoint of a running daemon: counters against a
# replay's known counts, estimates against the offline run, /health 200 while
# fed and 503 once the inputs stop, a taken port refused. HTTP and DDS on
# loopback only.
if(TARGET ssrbiasd AND TARGET ssrbias-replay AND SSRBIAS_PYTHON)
  add_test(NAME dds.metrics_endpoint
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/metrics_test.py
      --daemon $<TARGET_FILE:ssrbiasd>
      --replay $<TARGET_FILE:ssrbias-replay>
      --probe $<TARGET_FILE:ssrbias-dds-probe>
      --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
      --domain 0
      --work ${CMAKE_CURRENT_BINARY_DIR}/dds_metrics)
  set_tests_properties(dds.metrics_endpoint PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 120 LABELS "dds;integration")
endif()

# The in-line guarantee over DDS: a live daemon refuses replays
# (its checkpoint untouched), a frozen consumer costs the healthy one
# nothing, and a hot standby takes over from a killed primary within the
# liveliness lease with zero duplicates. Loopback only.
if(TARGET ssrbiasd AND TARGET ssrbias-replay AND SSRBIAS_PYTHON)
  add_test(NAME dds.inline_isolation_consumer_failover
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/inline_dds_test.py
      --daemon $<TARGET_FILE:ssrbiasd>
      --replay $<TARGET_FILE:ssrbias-replay>
      --probe $<TARGET_FILE:ssrbias-dds-probe>
      --bench $<TARGET_FILE:ssrbias-dds-bench>
      --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
      --domain 0
      --work ${CMAKE_CURRENT_BINARY_DIR}/dds_inline)
  set_tests_properties(dds.inline_isolation_consumer_failover PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 240 LABELS "dds;integration")
endif()

# The config.yaml ssrbias-sim writes (no dds.profiles_file) runs as
# written with ssrbiasd. The default profile uses multicast, so the daemon runs
# in its own network namespace and /dev/shm (unshare): nothing leaves the host.
if(TARGET ssrbiasd AND TARGET ssrbias-sim AND SSRBIAS_PYTHON)
  add_test(NAME dds.sim_config_runs_with_the_daemon
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/sim_config_daemon_test.py
      --sim $<TARGET_FILE:ssrbias-sim> --daemon $<TARGET_FILE:ssrbiasd>
      --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
      --work ${CMAKE_CURRENT_BINARY_DIR}/dds_sim_config)
  set_tests_properties(dds.sim_config_runs_with_the_daemon PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 90 SKIP_RETURN_CODE 77 LABELS "dds;integration")
endif()

# Restarts: ssrbiasd with state.checkpoint killed with SIGKILL 21
# times at seeded random moments (inside checkpoint writes too) while
# ssrbias-replay --dds feeds it: every restart resumes the full state, the
# checkpoint is never torn, no σ ends below the uninterrupted run's; a file
# cut short is refused and moved aside.
if(TARGET ssrbiasd AND TARGET ssrbias-replay AND TARGET ssrbias-sim AND SSRBIAS_PYTHON)
  add_test(NAME dds.checkpoint_kill_loop
    COMMAND ${SSRBIAS_PYTHON} ${SSRBIAS_DDS_TEST_DIR}/checkpoint_kill_test.py
      --daemon $<TARGET_FILE:ssrbiasd>
      --replay $<TARGET_FILE:ssrbias-replay>
      --sim $<TARGET_FILE:ssrbias-sim>
      --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/network_4radar.yaml
      --profiles ${PROJECT_SOURCE_DIR}/config/dds_profiles_loopback.xml
      --domain 0
      --work ${CMAKE_CURRENT_BINARY_DIR}/dds_checkpoint_kill)
  set_tests_properties(dds.checkpoint_kill_loop PROPERTIES
    RUN_SERIAL TRUE TIMEOUT 180 LABELS "dds;integration")
endif()

# The daemon's batch path (CDR → queue → pipeline → corrected batch → CDR)
# allocates nothing per plot; replaces operator new: its own executable.
add_executable(ssrbias_dds_alloc_tests ${SSRBIAS_DDS_TEST_DIR}/batch_alloc_test.cpp)
target_link_libraries(ssrbias_dds_alloc_tests PRIVATE ssrbias_dds GTest::gtest_main Threads::Threads)
target_compile_options(ssrbias_dds_alloc_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(ssrbias_dds_alloc_tests TEST_PREFIX "dds." DISCOVERY_TIMEOUT 30)
