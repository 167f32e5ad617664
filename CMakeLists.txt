cmake_minimum_required(VERSION 3.25)
project(vireo VERSION 0.1.0 DESCRIPTION "Vision system for small unmanned helicopters" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(VIREO_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(VIREO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VIREO_TSAN "Build with ThreadSanitizer" OFF)
option(VIREO_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(VIREO_BUILD_GROUNDSTATION "Build the Qt ground station" ON)
option(VIREO_BUILD_TESTS "Build tests and benchmarks" ON)
# Off: an agent without the simulator and the renderer (and without the tests that need them),
# which flies a dataset or a camera; CI builds it (preset nosim).
option(VIREO_WITH_SIM "Build the simulator into the agent" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(VireoTargets)
include(VireoLayers)

find_package(Threads REQUIRED)
find_package(OpenSSL 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_subdirectory(shared)
add_subdirectory(agent)
if(VIREO_BUILD_GROUNDSTATION)
  add_subdirectory(groundstation)
endif()
if(VIREO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
vireo_check_layers()
