vireo_test(vireo-test-recorder SOURCES recorder_test.cpp DEPS vireo::recorder vireo::logjson LABELS unit)
