# The fuzzy engine and its files. fuzzylite (Debian libfuzzylite-dev) is a reference here only:
# it is linked into these tests and the benchmark, never into vireo::fuzzy.
find_library(FUZZYLITE_LIBRARY fuzzylite REQUIRED)
find_path(FUZZYLITE_INCLUDE_DIR fl/Headers.h REQUIRED)

set(fuzzy_resources "${CMAKE_CURRENT_SOURCE_DIR}/../../resources/controllers")
# Files from other tools (MATLAB, fuzzylite), kept as test data: they are not Vireo controllers.
set(fuzzy_test_data "${CMAKE_CURRENT_SOURCE_DIR}/data")

vireo_test(fuzzy_terms_test SOURCES terms_test.cpp layout_test.cpp DEPS vireo::fuzzy LABELS unit)
vireo_test(fuzzy_inference_test SOURCES inference_test.cpp exact_test.cpp DEPS vireo::fuzzy
           LABELS unit)
vireo_test(fuzzy_rules_test SOURCES rule_text_test.cpp validate_test.cpp DEPS vireo::fuzzy
           LABELS unit)
vireo_test(fuzzy_controller_test SOURCES controller_test.cpp system_test.cpp DEPS vireo::fuzzy
           LABELS unit)
vireo_test(fuzzy_slot_test SOURCES slot_test.cpp DEPS vireo::fuzzy Threads::Threads LABELS unit)
vireo_test(fuzzy_io_test SOURCES io_test.cpp defaults_test.cpp limits_test.cpp DEPS vireo::fuzzy_io
           LABELS unit)
target_compile_definitions(fuzzy_io_test PRIVATE VIREO_CONTROLLERS_DIR="${fuzzy_resources}"
  VIREO_FUZZY_TEST_DATA="${fuzzy_test_data}")

vireo_test(fuzzy_fuzzylite_test SOURCES fuzzylite_test.cpp random_controller.cpp
           DEPS vireo::fuzzy_io ${FUZZYLITE_LIBRARY} LABELS unit)
target_include_directories(fuzzy_fuzzylite_test SYSTEM PRIVATE "${FUZZYLITE_INCLUDE_DIR}")
target_compile_definitions(fuzzy_fuzzylite_test PRIVATE VIREO_CONTROLLERS_DIR="${fuzzy_resources}"
  VIREO_FUZZY_TEST_DATA="${fuzzy_test_data}")

if(TARGET vireo-fuzzy)
  vireo_test(fuzzy_cli_test SOURCES cli_test.cpp DEPS vireo::fuzzy_io LABELS unit)
  target_compile_definitions(fuzzy_cli_test PRIVATE VIREO_FUZZY_BIN="$<TARGET_FILE:vireo-fuzzy>"
    VIREO_CONTROLLERS_DIR="${fuzzy_resources}" VIREO_FUZZY_TEST_DATA="${fuzzy_test_data}"
    VIREO_TSAN_SUPPRESSIONS="${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp")
  add_dependencies(fuzzy_cli_test vireo-fuzzy)
endif()
