# Golden outputs of the offline job on every shipped scenario and its
# variants (tests/golden/golden.py): a refactor must leave the estimates
# bit-identical (the check allows 1e-12 relative and reports the worst).
# Re-record only for an intended change of the estimates:
#   /usr/bin/python3 tests/golden/golden.py record build tests/golden/data
if(SSRBIAS_PYTHON AND TARGET ssrbias-replay AND TARGET ssrbias-sim)
  add_test(NAME golden.offline_outputs
           COMMAND ${SSRBIAS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/golden.py check ${CMAKE_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/data)
  set_tests_properties(golden.offline_outputs PROPERTIES TIMEOUT 900 LABELS golden)
endif()
ssrbias_sanitizer_environment()
