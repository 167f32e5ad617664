# libFuzzer targets (VIREO_FUZZ=ON, the fuzz preset; tests/CMakeLists.txt adds this folder only
# then), one for every parser that reads outside input. `./vireo fuzz [TARGET] [SECONDS]` runs
# them; ctest (label fuzz) runs each briefly on its seed corpus, and .ci/run does that in CI.
#   cmake --preset fuzz && cmake --build build/fuzz --target vireo-fuzz
#   ctest --test-dir build/fuzz -L fuzz
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VIREO_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(this is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER})")
endif()
find_package(OpenCV 4 REQUIRED COMPONENTS core)

# Every library is instrumented through vireo_options (cmake/VireoTargets.cmake); a target adds
# libFuzzer's main.
add_custom_target(vireo-fuzz)
function(vireo_fuzz_target name source)
  cmake_parse_arguments(ARG "" "" "DEPS;DEFINES" ${ARGN})
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE vireo_options ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINES})
  add_dependencies(vireo-fuzz ${name})
endfunction()

# The link's datagram decoder (issue 2).
vireo_fuzz_target(vireo-fuzz-decoder decoder_fuzz.cpp DEPS vireo::protocol)
add_executable(vireo-fuzz-seeds make_seeds.cpp)
target_include_directories(vireo-fuzz-seeds PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo-fuzz-seeds PRIVATE vireo_options vireo::protocol)
add_dependencies(vireo-fuzz vireo-fuzz-seeds)

# The file readers (issue 14): controllers, rules, sensor.yaml, scenarios, frames, dataset CSVs.
vireo_fuzz_target(vireo-fuzz-json fuzzy_files_fuzz.cpp DEPS vireo::fuzzy_io
                  DEFINES VIREO_FUZZ_FORMAT=0)
vireo_fuzz_target(vireo-fuzz-fll fuzzy_files_fuzz.cpp DEPS vireo::fuzzy_io
                  DEFINES VIREO_FUZZ_FORMAT=1)
vireo_fuzz_target(vireo-fuzz-fis fuzzy_files_fuzz.cpp DEPS vireo::fuzzy_io
                  DEFINES VIREO_FUZZ_FORMAT=2)
vireo_fuzz_target(vireo-fuzz-rule rule_fuzz.cpp DEPS vireo::fuzzy)
foreach(input IN ITEMS "sensor_yaml:0" "scenario:1" "png:2" "jpeg:3" "dataset_csv:4")
  string(REPLACE ":" ";" parts "${input}")
  list(GET parts 0 what)
  list(GET parts 1 index)
  string(REPLACE "_" "-" target_name "vireo-fuzz-${what}")
  vireo_fuzz_target(${target_name} io_fuzz.cpp DEPS vireo::io vireo::sim opencv_core
                    DEFINES VIREO_FUZZ_INPUT=${index})
endforeach()
# The flight log reader (issue 17).
vireo_fuzz_target(vireo-fuzz-mcap mcap_fuzz.cpp DEPS vireo::flightlog)
add_executable(vireo-fuzz-file-seeds make_file_seeds.cpp)
target_link_libraries(vireo-fuzz-file-seeds PRIVATE vireo_options vireo::io vireo::sim vireo::fuzzy_io
                                                    vireo::flightlog)
target_compile_definitions(vireo-fuzz-file-seeds PRIVATE
  VIREO_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/resources/scenarios"
  VIREO_CONTROLLERS_DIR="${PROJECT_SOURCE_DIR}/resources/controllers"
  VIREO_FUZZY_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/fuzzy/data")
add_dependencies(vireo-fuzz vireo-fuzz-file-seeds)

# ctest: the seed corpora, then each target for a bounded time (VIREO_FUZZ_SECONDS, 10 s by
# default: about two minutes in all) from them; any crash, leak or sanitizer report fails it.
set(VIREO_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs under ctest")
set(seeds "${CMAKE_CURRENT_BINARY_DIR}/seeds")
add_test(NAME Fuzz.SeedCorpora COMMAND sh -c "$<TARGET_FILE:vireo-fuzz-seeds> ${seeds}/decoder \
  && $<TARGET_FILE:vireo-fuzz-file-seeds> ${seeds}")
set_tests_properties(Fuzz.SeedCorpora PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
foreach(what IN ITEMS decoder json fll fis rule sensor_yaml scenario png jpeg dataset_csv mcap)
  string(REPLACE "_" "-" target_name "vireo-fuzz-${what}")
  set(work "${CMAKE_CURRENT_BINARY_DIR}/corpus/${what}")
  add_test(NAME Fuzz.${what}FindsNothing
           COMMAND sh -c "mkdir -p ${work} && exec $<TARGET_FILE:${target_name}> \
             -max_total_time=${VIREO_FUZZ_SECONDS} -seed=1 -max_len=65536 -timeout=10 \
             -rss_limit_mb=2048 ${work} ${seeds}/${what}")
  set_tests_properties(Fuzz.${what}FindsNothing PROPERTIES FIXTURES_REQUIRED fuzz_seeds
                       LABELS fuzz TIMEOUT 300)
endforeach()
