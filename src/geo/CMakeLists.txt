# geo: core + GeographicLib (docs/design.md "Layers"): WGS-84 radar sites, the
# oblique stereographic system plane, slant range + Mode C height → plane.
add_library(ssrbias_geo
  oblique_stereographic.cpp
  mode_c_height.cpp
  wgs84_projection.cpp
)
target_include_directories(ssrbias_geo PUBLIC ${PROJECT_SOURCE_DIR}/include)
# Debian's FindGeographicLib gives variables, not a target.
target_include_directories(ssrbias_geo SYSTEM PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(ssrbias_geo PUBLIC ssrbias_core ${GeographicLib_LIBRARIES})
target_compile_options(ssrbias_geo PRIVATE ${SSRBIAS_WARNINGS})
set_target_properties(ssrbias_geo PROPERTIES POSITION_INDEPENDENT_CODE ON)
