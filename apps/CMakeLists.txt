# What the three programs share (apps/cli.hpp): the command-line conventions
# (CLI11, GNU long options, --help, --version, exit 2 on bad usage) and the
# version line, whose git revision is captured at every build.
find_package(CLI11 CONFIG REQUIRED)  # Debian: libcli11-dev (tools/install-deps.sh)
find_program(SSRBIAS_GIT git)
set(SSRBIAS_VERSION_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(ssrbias_version_header
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SSRBIAS_VERSION_DIR}/ssrbias_version.h -DVERSION=${PROJECT_VERSION}
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT=${SSRBIAS_GIT} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${SSRBIAS_VERSION_DIR}/ssrbias_version.h
  VERBATIM)
add_library(ssrbias_apps_common STATIC ${CMAKE_CURRENT_SOURCE_DIR}/cli.cpp)
add_dependencies(ssrbias_apps_common ssrbias_version_header)
target_include_directories(ssrbias_apps_common PRIVATE ${SSRBIAS_VERSION_DIR} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssrbias_apps_common PUBLIC ssrbias_io CLI11::CLI11)
target_compile_options(ssrbias_apps_common PRIVATE ${SSRBIAS_WARNINGS})

# Each application adds itself in its own file.
foreach(app replay sim daemon bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${app}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${app}.cmake)
  endif()
endforeach()
