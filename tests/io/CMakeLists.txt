# Unit tests of the io layer (config, CSV, summary, offline runner).
add_executable(io_tests
  config_test.cpp
  config_keys_test.cpp
  csv_reader_test.cpp
  adsb_csv_test.cpp
  writer_test.cpp
  offline_test.cpp
  checkpoint_test.cpp
  text_test.cpp
  time_merge_test.cpp
  recording_source_test.cpp
)
target_link_libraries(io_tests PRIVATE ssrbias_io yaml-cpp GTest::gtest_main nlohmann_json::nlohmann_json)
# config_keys_test reads the configuration reference it checks.
target_compile_definitions(io_tests PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(io_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(io_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)

# Replaces the global operator new to count allocations: kept apart.
add_executable(io_alloc_tests alloc_test.cpp)
target_link_libraries(io_alloc_tests PRIVATE ssrbias_io GTest::gtest_main)
target_compile_options(io_alloc_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(io_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)

# ASTERIX decoder, encoders, framings (link io only).
add_executable(asterix_tests
  asterix_decode_test.cpp
  asterix_cat001_test.cpp
  asterix_encode_test.cpp
  asterix_reader_test.cpp
  asterix_feed_test.cpp
  asterix_output_test.cpp
  asterix_out_test.cpp
  asterix_passthrough_test.cpp
)
target_link_libraries(asterix_tests PRIVATE ssrbias_io GTest::gtest_main)
target_compile_options(asterix_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(asterix_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)

# Wireshark's ASTERIX dissector as an independent decoder (skipped without tshark).
find_program(SSRBIAS_TSHARK_EXE tshark)
add_executable(asterix_tshark_tests asterix_tshark_test.cpp)
target_link_libraries(asterix_tshark_tests PRIVATE ssrbias_io GTest::gtest_main)
target_compile_options(asterix_tshark_tests PRIVATE ${SSRBIAS_WARNINGS})
if(SSRBIAS_TSHARK_EXE)
  target_compile_definitions(asterix_tshark_tests PRIVATE SSRBIAS_TSHARK="${SSRBIAS_TSHARK_EXE}")
endif()
gtest_discover_tests(asterix_tshark_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)

# The ASTERIX read path allocates nothing per record (replaces operator new: kept apart).
add_executable(asterix_alloc_tests asterix_alloc_test.cpp)
target_link_libraries(asterix_alloc_tests PRIVATE ssrbias_io GTest::gtest_main)
target_compile_options(asterix_alloc_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(asterix_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)

# A restart through the checkpoint file against the uninterrupted run:
# core behaviour, through io's text form; "checkpoint." so that the restart
# tests run with -R checkpoint.
add_executable(checkpoint_resume_tests checkpoint_resume_test.cpp)
target_link_libraries(checkpoint_resume_tests PRIVATE ssrbias_io GTest::gtest_main)
target_compile_options(checkpoint_resume_tests PRIVATE ${SSRBIAS_WARNINGS})
target_compile_definitions(checkpoint_resume_tests PRIVATE SSRBIAS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(checkpoint_resume_tests TEST_PREFIX "checkpoint." DISCOVERY_TIMEOUT 60 PROPERTIES LABELS io)
