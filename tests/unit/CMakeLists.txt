# Unit tests of the core: they link the core only (Eigen + std).
add_executable(core_tests
  measurement_model_test.cpp
  estimators_test.cpp
  pair_filter_test.cpp
  pipeline_test.cpp
  pipeline_inline_test.cpp
  network_clock_test.cpp
  options_test.cpp
  network_test.cpp
  network_options_test.cpp
)
target_link_libraries(core_tests PRIVATE ssrbias_core GTest::gtest_main)
target_compile_options(core_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# Allocation counting replaces the global operator new: its own executable.
add_executable(core_alloc_tests network_alloc_test.cpp)
target_link_libraries(core_alloc_tests PRIVATE ssrbias_core GTest::gtest_main)
target_compile_options(core_alloc_tests PRIVATE ${SSRBIAS_WARNINGS} -Wno-mismatched-new-delete)
gtest_discover_tests(core_alloc_tests DISCOVERY_TIMEOUT 60)
