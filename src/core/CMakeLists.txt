# core: Eigen + std only (docs/design.md "Layers"). No I/O, no logging, no DDS.
add_library(ssrbias_core
  types.cpp
  options.cpp
  aircraft_registry.cpp
  projection.cpp
  measurement_model.cpp
  block_accumulator.cpp
  estimators.cpp
  pair_filter.cpp
  combination.cpp
  transponder_filter.cpp
  pipeline_context.cpp
  radar_pairs.cpp
  aircraft_table.cpp
  track_links.cpp
  manoeuvre_imm.cpp
  pair_filter_bank.cpp
  network_filter_bank.cpp
  network_filter_bank_checkpoint.cpp
  network_group.cpp
  network_cold_start.cpp
  observability_guard.cpp
  jump_detector.cpp
  time_bias_shift.cpp
  fixed_transponder_stage.cpp
  publication.cpp
  network_clock.cpp
  pipeline.cpp
  pipeline_checkpoint.cpp
  cramer_rao.cpp
  network_filter.cpp
  plot_group.cpp
  identity_check.cpp
  plot_screen.cpp
  radar_filter.cpp
  fixed_transponder.cpp
  network_cramer_rao.cpp
  adsb.cpp
  adsb_stage.cpp
)
target_include_directories(ssrbias_core PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ssrbias_core PUBLIC Eigen3::Eigen)
target_compile_options(ssrbias_core PRIVATE ${SSRBIAS_WARNINGS})
set_target_properties(ssrbias_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The stages live in their own translation units; link-time optimisation lets
# the per-plot path inline across them as it did when they were one class
# (core benchmark: README "Speed and memory"). Results are bit-identical
# (tests/golden): x86-64 baseline code has no FMA to contract into.
include(CheckIPOSupported)
check_ipo_supported(RESULT SSRBIAS_IPO OUTPUT SSRBIAS_IPO_ERROR LANGUAGES CXX)
if(SSRBIAS_IPO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT SSRBIAS_SANITIZE AND NOT SSRBIAS_FUZZ)
  set_property(TARGET ssrbias_core PROPERTY INTERPROCEDURAL_OPTIMIZATION TRUE)
endif()
