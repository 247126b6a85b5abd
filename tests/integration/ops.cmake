# ops layer tests: metrics registry and rendering, health verdict,
# listen-address rule, journald priorities, Fast DDS log rate limit. No network.
if(NOT TARGET ssrbias_ops)
  return()
endif()
add_executable(ssrbias_ops_tests ${PROJECT_SOURCE_DIR}/tests/ops/ops_test.cpp)
target_link_libraries(ssrbias_ops_tests PRIVATE ssrbias_ops ssrbias_io GTest::gtest_main Threads::Threads)
target_compile_options(ssrbias_ops_tests PRIVATE ${SSRBIAS_WARNINGS})
gtest_discover_tests(ssrbias_ops_tests TEST_PREFIX "ops." DISCOVERY_TIMEOUT 30)

# The counter tables of docs/reference/metrics.md and dds.md are written from
# the one list of each counter (tools/counter_docs.py): fails when stale.
add_test(NAME counter_docs COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/counter_docs.py --check)
