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
