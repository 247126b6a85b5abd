# dds layer (docs/design.md "Layers"): io + Fast DDS. IDL types generated at build time
# by fastddsgen 2.3 (matches libfastrtps 2.9 / fastcdr 1.0). Everything that
# includes a Fast DDS header lives here, in apps/daemon.cpp and in
# apps/replay_dds.cpp: core and io never see it. (The replay's publisher and
# output parts use the generated message types only.)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_program(SSRBIAS_FASTDDSGEN fastddsgen REQUIRED)

set(SSRBIAS_IDL ${PROJECT_SOURCE_DIR}/idl/ssrbias_msgs.idl)
set(SSRBIAS_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SSRBIAS_GEN_SOURCES
  ${SSRBIAS_GEN_DIR}/ssrbias_msgs.h
  ${SSRBIAS_GEN_DIR}/ssrbias_msgs.cxx
  ${SSRBIAS_GEN_DIR}/ssrbias_msgsPubSubTypes.h
  ${SSRBIAS_GEN_DIR}/ssrbias_msgsPubSubTypes.cxx)
file(MAKE_DIRECTORY ${SSRBIAS_GEN_DIR})
add_custom_command(
  OUTPUT ${SSRBIAS_GEN_SOURCES}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SSRBIAS_GEN_DIR}
  COMMAND ${SSRBIAS_FASTDDSGEN} -replace -d ${SSRBIAS_GEN_DIR} ${SSRBIAS_IDL}
  DEPENDS ${SSRBIAS_IDL}
  COMMENT "fastddsgen ${SSRBIAS_IDL}"
  VERBATIM)

# Generated code: compiled without the project's warning flags.
add_library(ssrbias_dds_msgs STATIC
  ${SSRBIAS_GEN_DIR}/ssrbias_msgs.cxx
  ${SSRBIAS_GEN_DIR}/ssrbias_msgsPubSubTypes.cxx)
target_include_directories(ssrbias_dds_msgs SYSTEM PUBLIC ${SSRBIAS_GEN_DIR})
target_link_libraries(ssrbias_dds_msgs PUBLIC fastrtps fastcdr)
set_target_properties(ssrbias_dds_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_library(ssrbias_dds
  entities.cpp
  mapping.cpp
  status_counters.cpp
  service.cpp
  service_process.cpp
  corrected_output.cpp
  status_publisher.cpp
  overload_shedder.cpp
  warm_start.cpp
  replay.cpp
  replay_publisher.cpp
  replay_outputs.cpp
  bridge.cpp
  log_bridge.cpp)
target_include_directories(ssrbias_dds PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ssrbias_dds
  PUBLIC ssrbias_io ssrbias_ops ssrbias_core ssrbias_dds_msgs fastrtps fastcdr
  PRIVATE spdlog::spdlog Threads::Threads)
target_compile_options(ssrbias_dds PRIVATE ${SSRBIAS_WARNINGS})
