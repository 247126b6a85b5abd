# Integration tests of ssrbias-replay (the built binary), on a self-contained
# two-radar data set written by replay_gen (tests/integration/replay_testdata.hpp):
# bad lines are skipped and counted and do not change the estimates; exit codes.
if(NOT TARGET ssrbias-replay)
  return()
endif()

add_executable(replay_gen ${CMAKE_CURRENT_LIST_DIR}/replay_gen.cpp)
target_link_libraries(replay_gen PRIVATE ssrbias_core)
target_compile_options(replay_gen PRIVATE ${SSRBIAS_WARNINGS})

set(REPLAY_DATA ${CMAKE_CURRENT_BINARY_DIR}/replay_data)
set(REPLAY $<TARGET_FILE:ssrbias-replay>)
set(REPLAY_EXPECT ${CMAKE_CURRENT_LIST_DIR}/replay_expect.cmake)
set(REPLAY_CHECK ${CMAKE_CURRENT_LIST_DIR}/replay_check_summary.cmake)

add_test(NAME replay.generate_data COMMAND replay_gen ${REPLAY_DATA})
set_tests_properties(replay.generate_data PROPERTIES FIXTURES_SETUP replay_data LABELS replay)

# Three runs of the same plots: clean, with bad lines, with shuffled columns.
foreach(run clean dirty shuffled)
  if(run STREQUAL "clean")
    set(plots plots.csv)
  else()
    set(plots plots_${run}.csv)
  endif()
  add_test(NAME replay.run_${run}
           COMMAND ssrbias-replay --config config.yaml --plots ${plots} --tracks tracks.csv
                   --summary ${run}.json --estimates ${run}_estimates.csv --corrected ${run}_corrected.csv
           WORKING_DIRECTORY ${REPLAY_DATA})
  set_tests_properties(replay.run_${run} PROPERTIES
    FIXTURES_REQUIRED replay_data FIXTURES_SETUP replay_${run} LABELS replay)
endforeach()
set_tests_properties(replay.run_dirty PROPERTIES
  PASS_REGULAR_EXPRESSION "plots_dirty.csv:[0-9]+: unknown radar \"R9\"")

add_test(NAME replay.clean_summary_shape
         COMMAND ${CMAKE_COMMAND} -DSUMMARY=clean.json -DRADARS=R1|R2 -DBOUNDS=truth_bounds.cmake -P ${REPLAY_CHECK}
         WORKING_DIRECTORY ${REPLAY_DATA})
set_tests_properties(replay.clean_summary_shape PROPERTIES FIXTURES_REQUIRED replay_clean LABELS replay)

add_test(NAME replay.dirty_estimates_equal_clean
         COMMAND ${CMAKE_COMMAND} -E compare_files clean_estimates.csv dirty_estimates.csv
         WORKING_DIRECTORY ${REPLAY_DATA})
add_test(NAME replay.dirty_corrected_equal_clean
         COMMAND ${CMAKE_COMMAND} -DCLEAN=clean_corrected.csv -DDIRTY=dirty_corrected.csv
                 -P ${CMAKE_CURRENT_LIST_DIR}/replay_corrected_rows.cmake
         WORKING_DIRECTORY ${REPLAY_DATA})
add_test(NAME replay.dirty_counts_bad_lines
         COMMAND ${CMAKE_COMMAND} -DSUMMARY=dirty.json -DCLEAN=clean.json -DEXPECTED=dirty_expected.cmake
                 -DRADARS=R1|R2 -P ${REPLAY_CHECK}
         WORKING_DIRECTORY ${REPLAY_DATA})
set_tests_properties(replay.dirty_estimates_equal_clean replay.dirty_corrected_equal_clean
                     replay.dirty_counts_bad_lines PROPERTIES
  FIXTURES_REQUIRED "replay_clean;replay_dirty" LABELS replay)

add_test(NAME replay.shuffled_estimates_equal_clean
         COMMAND ${CMAKE_COMMAND} -E compare_files clean_estimates.csv shuffled_estimates.csv
         WORKING_DIRECTORY ${REPLAY_DATA})
set_tests_properties(replay.shuffled_estimates_equal_clean PROPERTIES
  FIXTURES_REQUIRED "replay_clean;replay_shuffled" LABELS replay)

# Exit codes and one-line errors.
function(replay_expect name exit_code args)
  add_test(NAME replay.${name}
           COMMAND ${CMAKE_COMMAND} -DPROGRAM=${REPLAY} "-DARGS=${args}" -DWORKDIR=${REPLAY_DATA}
                   -DEXPECT_EXIT=${exit_code} ${ARGN} -P ${REPLAY_EXPECT})
  set_tests_properties(replay.${name} PROPERTIES FIXTURES_REQUIRED replay_data LABELS replay)
endfunction()

replay_expect(help_exits_0 0 "--help" "-DEXPECT_STDOUT=usage: ssrbias-replay")
replay_expect(no_arguments_exits_2 2 "" "-DEXPECT_STDERR=--config is required" -DONE_LINE=ON)
replay_expect(unknown_option_exits_2 2 "--config|config.yaml|--plots|plots.csv|--plot|x"
              "-DEXPECT_STDERR=unknown argument --plot" -DONE_LINE=ON)
replay_expect(missing_value_exits_2 2 "--config|config.yaml|--plots" "-DEXPECT_STDERR=--plots: 1 required P.csv missing"
              -DONE_LINE=ON)
replay_expect(bad_log_level_exits_2 2 "--config|config.yaml|--plots|plots.csv|--log-level|loud"
              "-DEXPECT_STDERR=--log-level: loud: must be one of" -DONE_LINE=ON)
replay_expect(speed_without_dds_exits_2 2 "--config|config.yaml|--plots|plots.csv|--speed|2"
              "-DEXPECT_STDERR=--speed requires --dds" -DONE_LINE=ON)
replay_expect(missing_plots_exits_2 2 "--config|config.yaml|--plots|missing.csv"
              "-DEXPECT_STDERR=^ssrbias-replay: missing.csv: cannot open: No such file or directory\n$" -DONE_LINE=ON)
replay_expect(missing_column_exits_2 2 "--config|config.yaml|--plots|plots_missing_column.csv"
              "-DEXPECT_STDERR=plots_missing_column.csv:1: missing required column \"azimuth_deg\"" -DONE_LINE=ON)
replay_expect(missing_tracks_exits_2 2 "--config|config.yaml|--plots|plots.csv|--tracks|nope.csv"
              "-DEXPECT_STDERR=nope.csv: cannot open" -DONE_LINE=ON)
replay_expect(bad_config_exits_2 2 "--config|config_bad.yaml|--plots|plots.csv"
              "-DEXPECT_STDERR=config_bad.yaml: transponder.blok_period_s: unknown key" -DONE_LINE=ON)
replay_expect(missing_config_exits_2 2 "--config|nope.yaml|--plots|plots.csv"
              "-DEXPECT_STDERR=nope.yaml: cannot read" -DONE_LINE=ON)
replay_expect(unwritable_summary_exits_2 2 "--config|config.yaml|--plots|plots.csv|--summary|no/dir/s.json"
              "-DEXPECT_STDERR=no/dir/s.json: cannot write" -DONE_LINE=ON)
replay_expect(quiet_run_is_silent 0 "--config|config.yaml|--plots|plots_dirty.csv|--quiet"
              "-DEXPECT_STDERR=^$")
# system.projection wgs84: the app plugs the geo layer's projection into the
# pipeline; plots made through the same projection must give the biases back.
if(TARGET ssrbias_geo)
  target_link_libraries(replay_gen PRIVATE ssrbias_geo)
  target_compile_definitions(replay_gen PRIVATE REPLAY_GEN_HAVE_GEO)
  set(REPLAY_WGS84 ${CMAKE_CURRENT_BINARY_DIR}/replay_data_wgs84)
  add_test(NAME replay.wgs84_generate_data COMMAND replay_gen ${REPLAY_WGS84} --wgs84)
  add_test(NAME replay.wgs84_run
           COMMAND ssrbias-replay --config config.yaml --plots plots.csv --tracks tracks.csv --summary summary.json
           WORKING_DIRECTORY ${REPLAY_WGS84})
  add_test(NAME replay.wgs84_estimates
           COMMAND ${CMAKE_COMMAND} -DSUMMARY=summary.json -DRADARS=R1|R2 -DBOUNDS=truth_bounds.cmake -P ${REPLAY_CHECK}
           WORKING_DIRECTORY ${REPLAY_WGS84})
  set_tests_properties(replay.wgs84_generate_data PROPERTIES FIXTURES_SETUP replay_wgs84_data LABELS replay)
  set_tests_properties(replay.wgs84_run PROPERTIES
    FIXTURES_REQUIRED replay_wgs84_data FIXTURES_SETUP replay_wgs84_run LABELS replay)
  set_tests_properties(replay.wgs84_estimates PROPERTIES FIXTURES_REQUIRED replay_wgs84_run LABELS replay)
endif()

if(NOT TARGET ssrbias_dds)
  replay_expect(dds_without_dds_exits_2 2 "--config|config.yaml|--plots|plots.csv|--dds"
                "-DEXPECT_STDERR=built without DDS" -DONE_LINE=ON)
endif()

# --asterix: the paper scenario written as CAT048 and replayed from
# the recording gives the CSV replay's estimates within the format's
# quantisation (tests/integration/asterix_replay_test.py).
if(TARGET ssrbias-sim AND SSRBIAS_PYTHON)
  add_executable(asterix_from_csv ${CMAKE_CURRENT_LIST_DIR}/asterix_from_csv.cpp)
  target_link_libraries(asterix_from_csv PRIVATE ssrbias_io)
  target_compile_options(asterix_from_csv PRIVATE ${SSRBIAS_WARNINGS})
  add_test(NAME replay.asterix_equals_csv
           COMMAND ${SSRBIAS_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/asterix_replay_test.py
                   --sim $<TARGET_FILE:ssrbias-sim> --replay $<TARGET_FILE:ssrbias-replay>
                   --convert $<TARGET_FILE:asterix_from_csv>
                   --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
                   --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_replay)
  set_tests_properties(replay.asterix_equals_csv PROPERTIES LABELS replay TIMEOUT 120)
endif()

# CAT021: ssrbias-sim --adsb --asterix writes the ADS-B reports as
# CAT021; replayed, they give the --adsb CSV replay's ADS-B section; flat
# without system.origin and damaged CAT021 blocks are counted, never fatal
# (tests/integration/asterix_adsb_test.py). CAT021 positions are WGS-84: the
# simulator needs the geo layer to write them.
if(TARGET ssrbias-sim AND TARGET ssrbias_geo AND SSRBIAS_PYTHON)
  add_test(NAME replay.asterix_cat021_equals_adsb_csv
           COMMAND ${SSRBIAS_PYTHON} ${CMAKE_CURRENT_LIST_DIR}/asterix_adsb_test.py
                   --sim $<TARGET_FILE:ssrbias-sim> --replay $<TARGET_FILE:ssrbias-replay>
                   --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
                   --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_adsb)
  set_tests_properties(replay.asterix_cat021_equals_adsb_csv PROPERTIES LABELS replay TIMEOUT 120)
  # Pass-through: every block that is not CAT048 (CAT034, CAT021, CAT062,
  # CAT001, CAT008) in --asterix-out once, byte for byte, in its place; a
  # recording with 7 foreign bytes in front, or a bad first LEN, still read
  # (tests/dds/asterix_passthrough_test.py --part offline).
  add_test(NAME replay.asterix_passthrough
           COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tests/dds/asterix_passthrough_test.py --part offline
                   --sim $<TARGET_FILE:ssrbias-sim> --replay $<TARGET_FILE:ssrbias-replay>
                   --scenario ${PROJECT_SOURCE_DIR}/config/scenarios/paper_2radar.yaml
                   --work ${CMAKE_CURRENT_BINARY_DIR}/asterix_passthrough)
  set_tests_properties(replay.asterix_passthrough PROPERTIES LABELS replay TIMEOUT 120)
endif()
