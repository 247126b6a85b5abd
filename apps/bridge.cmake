# ssrbias-asterix-bridge: live ASTERIX over UDP <-> the service's DDS topics
# The Fast DDS side is src/dds/bridge.cpp; this file is the command line.
if(TARGET ssrbias_dds)
  add_executable(ssrbias-asterix-bridge ${CMAKE_CURRENT_SOURCE_DIR}/bridge.cpp)
  target_link_libraries(ssrbias-asterix-bridge PRIVATE ssrbias_apps_common ssrbias_dds ssrbias_io spdlog::spdlog Threads::Threads)
  target_compile_options(ssrbias-asterix-bridge PRIVATE ${SSRBIAS_WARNINGS})
  install(TARGETS ssrbias-asterix-bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
