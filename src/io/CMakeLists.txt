# io: configuration, CSV files, summary JSON and the offline runner
# (docs/design.md "Layers": io may use core, geo, yaml-cpp, spdlog and its {fmt}).
add_library(ssrbias_io
  text.cpp
  config.cpp
  config_parser.cpp
  config_sites.cpp
  config_sections.cpp
  config_reference.cpp
  csv_reader.cpp
  adsb_csv.cpp
  csv_writer.cpp
  summary.cpp
  offline.cpp
  recording_source.cpp
  checkpoint.cpp
  time_merge.cpp
  asterix_uap.cpp
  asterix_cat001.cpp
  asterix_cat048.cpp
  asterix_cat021.cpp
  asterix_cat062.cpp
  asterix_decode.cpp
  asterix_encode.cpp
  asterix_encode_cat001.cpp
  asterix_framing.cpp
  asterix_reader.cpp
  asterix_feed.cpp
  asterix_output.cpp
  asterix_out.cpp
  udp.cpp
)
target_include_directories(ssrbias_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ssrbias_io PUBLIC ssrbias_core PRIVATE yaml-cpp spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
target_compile_features(ssrbias_io PUBLIC cxx_std_20)
target_compile_options(ssrbias_io PRIVATE ${SSRBIAS_WARNINGS})
set_target_properties(ssrbias_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
# dds.profiles_file absent: the installed profile (config/dds_profiles.xml,
# installed into <sysconfdir>/ssrbias), its path baked in here. A program run
# from the build tree before `cmake --install` finds no installed file and
# takes the source tree's copy instead (DefaultDdsProfilesFile in config.cpp).
target_compile_definitions(ssrbias_io PRIVATE
  SSRBIAS_INSTALLED_DDS_PROFILES="${CMAKE_INSTALL_FULL_SYSCONFDIR}/ssrbias/dds_profiles.xml"
  SSRBIAS_SOURCE_DDS_PROFILES="${PROJECT_SOURCE_DIR}/config/dds_profiles.xml")

# The key, default and rule columns of the configuration reference, written
# from the parser's key tables (the meaning column is the doc's own):
#   cmake --build build --target config-reference
# The test ConfigReference.DocMatchesTheKeyTables fails while the doc is out of date.
add_executable(ssrbias-config-reference config_reference_main.cpp)
target_link_libraries(ssrbias-config-reference PRIVATE ssrbias_io)
target_compile_options(ssrbias-config-reference PRIVATE ${SSRBIAS_WARNINGS})
add_custom_target(config-reference
  COMMAND ssrbias-config-reference ${PROJECT_SOURCE_DIR}/docs/reference/configuration.md
  COMMENT "Writing the key tables of docs/reference/configuration.md"
  VERBATIM)
