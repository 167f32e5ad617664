vireo_test(vireo-test-recorder SOURCES recorder_test.cpp DEPS vireo::recorder vireo::logjson LABELS unit)
# The independent reader (@mcap/core on Node, tests/mcap_js; ./vireo setup installs it).
vireo_test(vireo-test-recorder-mcapjs SOURCES mcap_core_test.cpp
           DEPS vireo::recorder vireo::logjson vireo_test_support LABELS unit)
