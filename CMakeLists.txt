cmake_minimum_required(VERSION 3.22)
project(ssrbias VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SSRBIAS_BUILD_DDS "Build the Fast DDS layer, ssrbiasd and replay --dds" ON)
option(SSRBIAS_BUILD_TESTS "Build the tests" ON)
option(SSRBIAS_BUILD_BENCHMARKS "Build the benchmarks" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer over the whole build (tests
# included); an error stops the test that hit it. Use a Debug or RelWithDebInfo
# build type. Suppressions for findings inside Fast DDS only: tests/sanitizers/.
# float-cast-overflow (a NaN or huge double converted to an integer) is UB that
# GCC's -fsanitize=undefined leaves out and clang's includes: named here so the
# GCC build catches what NaN/inf inputs would do to a time or index cast.
option(SSRBIAS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(SSRBIAS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif()
# libFuzzer harnesses (tests/fuzz, clang only). The whole build is compiled
# with coverage instrumentation and ASan/UBSan, so the harnesses see into every
# library they call; configure a build tree of its own for it (build-fuzz).
option(SSRBIAS_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
if(SSRBIAS_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# GeographicLib on Debian ships only a Find module.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)

# Debian's python3 with python3-matplotlib (not whatever python3 is first on PATH).
find_program(SSRBIAS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SSRBIAS_PYTHON)
  find_program(SSRBIAS_PYTHON NAMES python3)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GeographicLib REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

set(SSRBIAS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

include(GNUInstallDirs)

add_subdirectory(src/core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/geo/CMakeLists.txt)
  add_subdirectory(src/geo)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/io/CMakeLists.txt)
  add_subdirectory(src/io)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/ops/CMakeLists.txt)
  add_subdirectory(src/ops)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/sim/CMakeLists.txt)
  add_subdirectory(src/sim)
endif()
if(SSRBIAS_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/dds/CMakeLists.txt)
  add_subdirectory(src/dds)
endif()
add_subdirectory(apps)
include(deploy/install.cmake)

if(SSRBIAS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

