find_package(nlohmann_json 3 REQUIRED)
set(VIREO_MCAP_CONFORMANCE_DIR "${PROJECT_SOURCE_DIR}/../shared/data/mcap-conformance"
    CACHE PATH "The MCAP project's reader conformance files (416 .mcap with .json)")
add_library(vireo_flightlog_test_support STATIC record_json.cpp record_from_json.cpp suite.cpp)
target_include_directories(vireo_flightlog_test_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo_flightlog_test_support PUBLIC vireo::flightlog nlohmann_json::nlohmann_json
                      PRIVATE vireo_options)
vireo_test(flightlog_conformance_test SOURCES conformance_test.cpp
           DEPS vireo_flightlog_test_support LABELS unit)
target_compile_definitions(flightlog_conformance_test
                           PRIVATE VIREO_MCAP_CONFORMANCE_DIR="${VIREO_MCAP_CONFORMANCE_DIR}")
vireo_test(flightlog_rebuilt_suite_test SOURCES rebuilt_suite_test.cpp
           DEPS vireo_flightlog_test_support LABELS unit)
target_compile_definitions(flightlog_rebuilt_suite_test
                           PRIVATE VIREO_MCAP_CONFORMANCE_DIR="${VIREO_MCAP_CONFORMANCE_DIR}")
vireo_test(flightlog_writer_test SOURCES writer_test.cpp DEPS vireo::flightlog LABELS unit)
vireo_test(flightlog_reader_errors_test SOURCES reader_errors_test.cpp DEPS vireo::flightlog
           LABELS unit)
vireo_test(flightlog_summary_reader_test SOURCES summary_reader_test.cpp DEPS vireo::flightlog
           LABELS unit)
