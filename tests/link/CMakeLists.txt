vireo_test(link_test SOURCES link_test.cpp DEPS vireo::link GTest::gmock LABELS unit)
