vireo_test(transport_test SOURCES transport_test.cpp DEPS vireo::transport GTest::gmock LABELS unit)
