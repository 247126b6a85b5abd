# io: configuration, CSV files, summary JSON and the offline runner
# (DESIGN "Layers": io may use core, geo, yaml-cpp, spdlog).
add_library(ssrbias_io
  text.cpp
  config.cpp
  csv_reader.cpp
  csv_writer.cpp
  summary.cpp
  offline.cpp
  checkpoint.cpp
  asterix_decode.cpp
  asterix_encode.cpp
  asterix_reader.cpp
  asterix_feed.cpp
  asterix_output.cpp
)
target_include_directories(ssrbias_io PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ssrbias_io PUBLIC ssrbias_core PRIVATE yaml-cpp spdlog::spdlog)
target_compile_features(ssrbias_io PUBLIC cxx_std_20)
target_compile_options(ssrbias_io PRIVATE ${SSRBIAS_WARNINGS})
set_target_properties(ssrbias_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
