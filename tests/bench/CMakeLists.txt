# Google Benchmark programs: built with the tests, run by ./vireo bench (pinned to one core),
# never by ctest (speed is measured here, not asserted in unit tests).
find_package(benchmark REQUIRED)

add_executable(vireo-bench-protocol protocol_bench.cpp)
target_link_libraries(vireo-bench-protocol PRIVATE vireo_options vireo::protocol OpenSSL::Crypto
                                                   benchmark::benchmark)

# The fuzzy engine against fuzzylite (Debian libfuzzylite-dev, a reference for the tests and this
# benchmark only, never linked into vireo::fuzzy).
find_library(FUZZYLITE_LIBRARY fuzzylite REQUIRED)
add_executable(vireo-bench-fuzzy fuzzy_bench.cpp)
target_link_libraries(vireo-bench-fuzzy PRIVATE vireo_options vireo::fuzzy vireo::fuzzy_io
                                                ${FUZZYLITE_LIBRARY} benchmark::benchmark)
target_compile_definitions(vireo-bench-fuzzy PRIVATE
  VIREO_CONTROLLERS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")
