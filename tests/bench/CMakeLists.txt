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
  # The per-plot path on the whole-loop benchmark's file (issue 12).
  add_executable(replay_bench replay_bench.cpp)
  target_link_libraries(replay_bench PRIVATE ssrbias_io ssrbias_core benchmark::benchmark)
  target_compile_options(replay_bench PRIVATE ${SSRBIAS_WARNINGS})
endif()
