# ops layer: metrics registry and Prometheus rendering, the HTTP
# endpoint (cpp-httplib), systemd notifications and journald priorities
# (libsystemd). Uses io (config types, the listen-address rule) and core types;
# the dds layer feeds the registry, apps/daemon.cpp starts the endpoint.
# security.cpp: the dds.security files checked at start (OpenSSL).
find_package(PkgConfig REQUIRED)
pkg_check_modules(SSRBIAS_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(SSRBIAS_LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# dds.security start-up check: OpenSSL 3, the library Fast DDS's
# security plugins link (Debian: libssl-dev).
find_package(OpenSSL 3 REQUIRED)

add_library(ssrbias_ops metrics.cpp http_server.cpp systemd.cpp security.cpp)
target_include_directories(ssrbias_ops PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(ssrbias_ops
  PUBLIC ssrbias_io ssrbias_core spdlog::spdlog
  PRIVATE PkgConfig::SSRBIAS_HTTPLIB PkgConfig::SSRBIAS_LIBSYSTEMD OpenSSL::Crypto Threads::Threads)
target_compile_options(ssrbias_ops PRIVATE ${SSRBIAS_WARNINGS})
target_compile_definitions(ssrbias_ops PRIVATE SSRBIAS_VERSION="${PROJECT_VERSION}")
