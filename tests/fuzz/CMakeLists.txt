# libFuzzer harness of the ASTERIX decoder (option SSRBIAS_FUZZ, clang only).
# The decoder sources are compiled into the harness with the sanitizers and
# coverage instrumentation; the rest of the project is untouched.
add_executable(asterix_fuzz
  asterix_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/src/io/asterix_decode.cpp
  ${PROJECT_SOURCE_DIR}/src/io/asterix_encode.cpp
  ${PROJECT_SOURCE_DIR}/src/io/asterix_reader.cpp
)
target_include_directories(asterix_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src/io)
target_link_libraries(asterix_fuzz PRIVATE Eigen3::Eigen)
target_compile_options(asterix_fuzz PRIVATE ${SSRBIAS_WARNINGS} -g -O1 -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined)
target_link_options(asterix_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)

# A short run on the seed corpus (new inputs go to the build tree, never the source).
set(_fuzz_work ${CMAKE_CURRENT_BINARY_DIR}/asterix_corpus)
add_test(NAME asterix_fuzz_short
         COMMAND sh -c "mkdir -p '${_fuzz_work}' && exec '$<TARGET_FILE:asterix_fuzz>' '${_fuzz_work}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/asterix' -max_total_time=30 -max_len=8192 -print_final_stats=1")
set_tests_properties(asterix_fuzz_short PROPERTIES LABELS fuzz TIMEOUT 120)
