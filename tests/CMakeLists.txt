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
endfunction()
add_subdirectory(unit)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/io/CMakeLists.txt)
  add_subdirectory(io)
endif()
add_subdirectory(integration)
add_subdirectory(golden)
if(SSRBIAS_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
# Corpus replays in every build; the libFuzzer binaries with SSRBIAS_FUZZ.
add_subdirectory(fuzz)
