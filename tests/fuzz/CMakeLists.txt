# Fuzz harnesses (README "Reliability"). Each <name>_fuzz.cpp defines
# LLVMFuzzerTestOneInput and has a seed corpus in corpus/<name>/.
#  - Every build: <name>_replay runs the committed corpus through the harness
#    without libFuzzer (replay_main.cpp), ctest fuzz_corpus.<name> — so the
#    GCC build of CI replays every regression input.
#  - SSRBIAS_FUZZ=ON (clang; the whole tree then carries coverage and
#    ASan/UBSan, see the top-level CMakeLists): <name>_fuzz, the libFuzzer
#    binary, and ctest fuzz_short.<name>, 20 s of fuzzing from the corpus.
# A long run (README):
#   mkdir -p /tmp/c && build-fuzz/tests/fuzz/<name>_fuzz /tmp/c tests/fuzz/corpus/<name> -max_total_time=600
if(SSRBIAS_FUZZ AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SSRBIAS_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()

function(ssrbias_fuzz_harness name max_len)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  add_executable(${name}_replay ${name}_fuzz.cpp replay_main.cpp)
  target_link_libraries(${name}_replay PRIVATE ${ARGN})
  target_compile_options(${name}_replay PRIVATE ${SSRBIAS_WARNINGS})
  add_test(NAME fuzz_corpus.${name} COMMAND ${name}_replay ${corpus})
  set_tests_properties(fuzz_corpus.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  if(SSRBIAS_FUZZ)
    add_executable(${name}_fuzz ${name}_fuzz.cpp)
    target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
    target_compile_options(${name}_fuzz PRIVATE ${SSRBIAS_WARNINGS} -g)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    # New inputs go to the build tree, never the source tree.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
    add_test(NAME fuzz_short.${name}
             COMMAND sh -c "mkdir -p '${work}' && exec '$<TARGET_FILE:${name}_fuzz>' '${work}' '${corpus}' -max_total_time=20 -max_len=${max_len} -timeout=10 -print_final_stats=1")
    set_tests_properties(fuzz_short.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
  endif()
endfunction()

ssrbias_fuzz_harness(asterix 8192 ssrbias_io)
ssrbias_fuzz_harness(csv 8192 ssrbias_io)
ssrbias_fuzz_harness(config 8192 ssrbias_io)
ssrbias_fuzz_harness(checkpoint 8192 ssrbias_io)
if(TARGET ssrbias_geo)
  ssrbias_fuzz_harness(pipeline 16384 ssrbias_core ssrbias_geo)
endif()
ssrbias_sanitizer_environment()
