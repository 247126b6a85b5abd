find_package(GTest REQUIRED)
include(GoogleTest)

# SSRBIAS_SANITIZE: the suppression files (tests/sanitizers/, Fast DDS only,
# each line with its reason) reach every test through its ENVIRONMENT; a
# directory's CMakeLists calls ssrbias_sanitizer_environment() after its
# add_test()s. print_stacktrace: a UBSan report names the line.
set(SSRBIAS_SANITIZER_ENV
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/lsan.supp:print_suppressions=0"
    "UBSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/sanitizers/ubsan.supp:print_stacktrace=1")
function(ssrbias_sanitizer_environment)
  if(NOT SSRBIAS_SANITIZE)
    return()
  endif()
  get_property(tests DIRECTORY PROPERTY TESTS)
  if(tests)
    set_property(TEST ${tests} APPEND PROPERTY ENVIRONMENT ${SSRBIAS_SANITIZER_ENV})
  endif()
  # Inside Fast DDS 2.9: deleting a participant deletes its
  # StatisticsReaderImpl through a pointer of another size (libfastrtps
  # allocates and frees it; new-delete-type-mismatch). ASan cannot suppress
  # that report by location, only by this option, so it is set for the tests
  # that run DDS participants (labels dds, install) and nowhere else.
  foreach(test IN LISTS tests)
    get_property(labels TEST ${test} PROPERTY LABELS)
    if("dds" IN_LIST labels OR "install" IN_LIST labels)
      set_property(TEST ${test} APPEND PROPERTY ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0")
    endif()
  endforeach()
endfunction()

# A Monte Carlo test executable (fixed seeds, label montecarlo):
#   ssrbias_montecarlo_tests(name SOURCES a.cpp… [LIBS l…] [TIMEOUT s] [PREFIX p])
# LIBS defaults to the flat simulator and the core; TIMEOUT to 600 s.
function(ssrbias_montecarlo_tests name)
  cmake_parse_arguments(MC "" "TIMEOUT;PREFIX" "SOURCES;LIBS" ${ARGN})
  if(NOT MC_LIBS)
    set(MC_LIBS ssrbias_sim_yaml ssrbias_core)
  endif()
  if(NOT MC_TIMEOUT)
    set(MC_TIMEOUT 600)
  endif()
  set(prefix)
  if(MC_PREFIX)
    set(prefix TEST_PREFIX ${MC_PREFIX})
  endif()
  add_executable(${name} ${MC_SOURCES})
  target_link_libraries(${name} PRIVATE ${MC_LIBS} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${SSRBIAS_WARNINGS})
  target_compile_definitions(${name} PRIVATE SSRBIAS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} ${prefix} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${MC_TIMEOUT} LABELS montecarlo)
endfunction()

add_subdirectory(unit)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
add_subdirectory(integration)
add_subdirectory(golden)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/docs/CMakeLists.txt)
  add_subdirectory(docs)
endif()
if(SSRBIAS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
# Corpus replays in every build; the libFuzzer binaries with SSRBIAS_FUZZ.
add_subdirectory(fuzz)
