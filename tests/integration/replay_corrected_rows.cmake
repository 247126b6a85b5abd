# In-line guarantee on a dirty file: every line that parses leaves on the
# corrected output (bad ones forwarded as measured, with their reason in the
# status column), and the rows with status "corrected" are exactly the clean
# file's corrected output, in order.
#   cmake -DCLEAN=clean_corrected.csv -DDIRTY=dirty_corrected.csv -P replay_corrected_rows.cmake
file(STRINGS ${CLEAN} clean_lines)
file(STRINGS ${DIRTY} dirty_lines)
set(kept "")
set(forwarded 0)
foreach(line IN LISTS dirty_lines)
  if(line MATCHES ",corrected$" OR line MATCHES ",status$")
    list(APPEND kept "${line}")
  else()
    math(EXPR forwarded "${forwarded} + 1")
    if(line MATCHES ",malformed$")
      message(FATAL_ERROR "an unparseable line was forwarded: ${line}")
    endif()
  endif()
endforeach()
if(NOT kept STREQUAL clean_lines)
  message(FATAL_ERROR "the corrected rows of ${DIRTY} differ from ${CLEAN}")
endif()
if(forwarded EQUAL 0)
  message(FATAL_ERROR "${DIRTY}: no bad line was forwarded as measured")
endif()
message(STATUS "${forwarded} bad lines forwarded as measured; corrected rows equal the clean file's")
