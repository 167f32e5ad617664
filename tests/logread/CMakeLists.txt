vireo_test(vireo-test-logread SOURCES logread_test.cpp tool_test.cpp chunk_prefetch_test.cpp
           DEPS vireo::logread vireo::recorder vireo::logjson vireo_test_support LABELS unit)
# tool_test.cpp runs the binary itself.
target_compile_definitions(vireo-test-logread PRIVATE VIREO_LOG_TOOL="$<TARGET_FILE:vireo-log>")
add_dependencies(vireo-test-logread vireo-log)
