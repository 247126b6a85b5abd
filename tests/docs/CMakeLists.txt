# The README and docs/: every relative link and #anchor resolves, and no text
# names a tracker issue by number (tools/check_docs.py).
if(SSRBIAS_PYTHON)
  add_test(NAME docs.links
           COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_docs.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.links PROPERTIES TIMEOUT 60 LABELS docs)
endif()
