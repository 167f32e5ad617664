# Google Benchmark programs: built with the tests, run by ./vireo bench (pinned to one core),
# never by ctest (speed is measured here, not asserted in unit tests).
find_package(benchmark REQUIRED)

add_executable(vireo-bench-protocol protocol_bench.cpp)
target_link_libraries(vireo-bench-protocol PRIVATE vireo_options vireo::protocol OpenSSL::Crypto
                                                   benchmark::benchmark)
