# libFuzzer targets (VIREO_FUZZ=ON; tests/CMakeLists.txt adds this folder only then).
#   cmake -S . -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DVIREO_FUZZ=ON \
#         -DVIREO_BUILD_GROUNDSTATION=OFF
#   build/fuzz/tests/fuzz/vireo-fuzz-seeds corpus && build/fuzz/tests/fuzz/vireo-fuzz-decoder corpus
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VIREO_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "(this is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER})")
endif()

set(VIREO_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                          -fno-omit-frame-pointer)

# Coverage feedback has to come from the code under test, not only from the target's own file:
# the protocol library is built with the fuzzer's instrumentation (without its main), and whatever
# links it gets the sanitizer runtimes.
target_compile_options(vireo_protocol PRIVATE -fsanitize=fuzzer-no-link ${VIREO_FUZZ_SANITIZERS})
target_link_options(vireo_protocol INTERFACE -fsanitize=address,undefined)

add_executable(vireo-fuzz-decoder decoder_fuzz.cpp)
target_include_directories(vireo-fuzz-decoder PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_compile_options(vireo-fuzz-decoder PRIVATE -fsanitize=fuzzer ${VIREO_FUZZ_SANITIZERS})
target_link_options(vireo-fuzz-decoder PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(vireo-fuzz-decoder PRIVATE vireo_options vireo::protocol)

add_executable(vireo-fuzz-seeds make_seeds.cpp)
target_include_directories(vireo-fuzz-seeds PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(vireo-fuzz-seeds PRIVATE vireo_options vireo::protocol)

# A short run in ctest: the seed corpus plus 20,000 mutations must find nothing.
set(seeds "${CMAKE_CURRENT_BINARY_DIR}/seeds")
add_test(NAME DecoderFuzz.SeedCorpus COMMAND vireo-fuzz-seeds "${seeds}")
set_tests_properties(DecoderFuzz.SeedCorpus PROPERTIES FIXTURES_SETUP fuzz_seeds LABELS fuzz)
add_test(NAME DecoderFuzz.TwentyThousandRunsFindNothing
         COMMAND vireo-fuzz-decoder -runs=20000 -seed=1 -max_len=2048 "${seeds}")
set_tests_properties(DecoderFuzz.TwentyThousandRunsFindNothing
                     PROPERTIES FIXTURES_REQUIRED fuzz_seeds LABELS fuzz)
