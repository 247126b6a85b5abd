find_package(benchmark REQUIRED)
add_executable(core_bench core_bench.cpp)
target_include_directories(core_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit)
target_link_libraries(core_bench PRIVATE ssrbias_core benchmark::benchmark)
