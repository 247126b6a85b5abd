# Each application adds itself in its own file.
foreach(app replay sim daemon)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${app}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${app}.cmake)
  endif()
endforeach()
