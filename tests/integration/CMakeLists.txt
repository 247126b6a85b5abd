# Each part of the project adds its integration tests in its own file.
foreach(part replay sim cli geo dds asterix_dds ops install montecarlo network track_link)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${part}.cmake)
  endif()
endforeach()
ssrbias_sanitizer_environment()
