find_package(benchmark REQUIRED)
add_executable(core_bench core_bench.cpp)
target_include_directories(core_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_link_libraries(core_bench PRIVATE ssrbias_core benchmark::benchmark)

# Radar networks: the scale benchmark (30 radars, 2,000 aircraft) and the
# scheme comparison behind the README table (tools/compare_schemes.sh).
if(TARGET ssrbias_sim)
  add_executable(network_bench network_bench.cpp)
  target_link_libraries(network_bench PRIVATE ssrbias_sim ssrbias_core benchmark::benchmark)
  target_compile_options(network_bench PRIVATE ${SSRBIAS_WARNINGS})
endif()
if(TARGET ssrbias_sim_yaml)
  add_executable(compare_schemes compare_schemes.cpp)
  target_link_libraries(compare_schemes PRIVATE ssrbias_sim_yaml ssrbias_core)
  target_compile_options(compare_schemes PRIVATE ${SSRBIAS_WARNINGS})
endif()

# Metrics: per-plot cost and one scrape (README "Operations").
if(TARGET ssrbias_ops)
  add_executable(ops_bench ops_bench.cpp)
  target_link_libraries(ops_bench PRIVATE ssrbias_ops benchmark::benchmark)
  target_compile_options(ops_bench PRIVATE ${SSRBIAS_WARNINGS})
endif()

# ASTERIX decoding throughput (io layer).
if(TARGET ssrbias_io)
  add_executable(asterix_bench asterix_bench.cpp)
  target_link_libraries(asterix_bench PRIVATE ssrbias_io benchmark::benchmark)
  target_compile_options(asterix_bench PRIVATE ${SSRBIAS_WARNINGS})
  # The per-plot path on the whole-loop benchmark's file.
  add_executable(replay_bench replay_bench.cpp)
  target_link_libraries(replay_bench PRIVATE ssrbias_io ssrbias_core benchmark::benchmark)
  target_compile_options(replay_bench PRIVATE ${SSRBIAS_WARNINGS})
endif()

# The per-plot paths the instruction budget counts (tools/perf_budget.py):
# the core pipeline with and without tracks and, with the DDS layer, the
# daemon's batch path without a participant.
if(TARGET ssrbias_io)
  add_executable(perf_probe perf_probe.cpp)
  target_link_libraries(perf_probe PRIVATE ssrbias_io ssrbias_core)
  target_compile_options(perf_probe PRIVATE ${SSRBIAS_WARNINGS})
  if(TARGET ssrbias_dds)
    target_link_libraries(perf_probe PRIVATE ssrbias_dds)
    target_compile_definitions(perf_probe PRIVATE SSRBIAS_PERF_PROBE_DDS)
  endif()
endif()

# The instruction budget (tools/perf_budget.py, tools/perf_budget.txt): the
# per-plot paths' instructions per plot, counted by callgrind on small files,
# fail when more than 10% over budget. Deterministic counts, no timing. The
# budget is that of the Release build with GCC (the default build): a Debug,
# sanitizer or fuzzing build, or another compiler, counts other instructions
# and does not register it.
if(TARGET perf_probe AND TARGET ssrbias-replay AND TARGET ssrbias-sim AND CMAKE_BUILD_TYPE STREQUAL "Release"
   AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT SSRBIAS_SANITIZE AND NOT SSRBIAS_FUZZ)
  add_test(NAME perf.instruction_budget
           COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/perf_budget.py --build ${CMAKE_BINARY_DIR})
  set_tests_properties(perf.instruction_budget PROPERTIES TIMEOUT 900 LABELS perf)
endif()
