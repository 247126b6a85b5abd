# The README and docs/: every relative link and #anchor resolves, and no text
# names a tracker issue by number (tools/check_docs.py).
if(SSRBIAS_PYTHON)
  add_test(NAME docs.links
           COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_docs.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.links PROPERTIES TIMEOUT 60 LABELS docs)
endif()

# The house's size rules on src/, apps/ and include/: no file over 600 lines,
# no function over 80, a unit test file for every core source
# (tools/check_sizes.py, function extents from Universal Ctags).
find_program(SSRBIAS_CTAGS NAMES ctags-universal universal-ctags)
if(SSRBIAS_PYTHON AND SSRBIAS_CTAGS)
  add_test(NAME docs.house_sizes
           COMMAND ${SSRBIAS_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_sizes.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(docs.house_sizes PROPERTIES TIMEOUT 60 LABELS docs)
endif()
