# Unit tests of the core: they link the core only (Eigen + std). One file per
# src/core/X.cpp (and per header-only stage): tests/unit/X_test.cpp.
add_executable(core_tests
  adsb_test.cpp
  adsb_stage_test.cpp
  aircraft_registry_test.cpp
  aircraft_table_test.cpp
  block_accumulator_test.cpp
  block_clock_test.cpp
  combination_test.cpp
  corrector_test.cpp
  cramer_rao_test.cpp
  estimators_test.cpp
  fixed_transponder_test.cpp
  fixed_transponder_stage_test.cpp
  fifo_ring_test.cpp
  identity_check_test.cpp
  jump_detector_test.cpp
  manoeuvre_imm_test.cpp
  measurement_model_test.cpp
  network_clock_test.cpp
  network_cold_start_test.cpp
  network_cramer_rao_test.cpp
  network_filter_test.cpp
  network_filter_bank_test.cpp
  network_filter_bank_checkpoint_test.cpp
  network_group_test.cpp
  observability_guard_test.cpp
  options_test.cpp
  pair_filter_test.cpp
  pair_filter_bank_test.cpp
  pipeline_test.cpp
  pipeline_checkpoint_test.cpp
  pipeline_inline_test.cpp
  pipeline_context_test.cpp
  plot_group_test.cpp
  plot_intake_test.cpp
  plot_screen_test.cpp
  projection_test.cpp
  publication_test.cpp
  radar_filter_test.cpp
  radar_pairs_test.cpp
  radar_set_test.cpp
  time_bias_test.cpp
  time_bias_shift_test.cpp
  track_links_test.cpp
  transponder_delays_test.cpp
  transponder_filter_test.cpp
  types_test.cpp
  units_test.cpp
)
target_link_libraries(core_tests PRIVATE ssrbias_core GTest::gtest_main)
target_compile_options(core_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(core_tests TEST_PREFIX "core." DISCOVERY_TIMEOUT 60)

# Allocation counting replaces the global operator new: its own executable.
add_executable(core_alloc_tests network_alloc_test.cpp)
target_link_libraries(core_alloc_tests PRIVATE ssrbias_core GTest::gtest_main)
target_compile_options(core_alloc_tests PRIVATE ${SSRBIAS_WARNINGS} -Wno-mismatched-new-delete)
gtest_discover_tests(core_alloc_tests TEST_PREFIX "core.alloc." DISCOVERY_TIMEOUT 60)
